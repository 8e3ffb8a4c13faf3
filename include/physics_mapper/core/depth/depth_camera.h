/**
 * @file depth_camera.h
 * @brief A pinhole depth camera: intrinsics, image size and its optical frame in the world.
 */
#pragma once

#include <Eigen/Core>
#include <string>

#include "physics_mapper/core/geometry/pose.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief The camera whose image validates a configuration (the report's future work, Sec. VI:
 * "comparison of this reconstructed world with the camera feed").
 *
 * Pinhole model without distortion (rectified images). `pose` is the optical frame in the world
 * frame (REP 103 optical convention: z forward, x right, y down). Pixel (u, v), counted from the
 * top-left pixel's centre, sees the ray through (u - cx) / fx, (v - cy) / fy, 1 in that frame;
 * depth is the z coordinate along the optical axis (REP 118), not the range along the ray.
 */
struct DepthCamera
{
  double fx = 0.0;  ///< focal length in pixels, > 0
  double fy = 0.0;  ///< focal length in pixels, > 0
  double cx = 0.0;  ///< principal point (pixels)
  double cy = 0.0;  ///< principal point (pixels)
  int width = 0;    ///< image columns, in [1, kMaxSize]
  int height = 0;   ///< image rows, in [1, kMaxSize]
  Pose pose;        ///< optical frame in the world frame

  static constexpr int kMaxSize = 16384;
  /** Largest |x/z| or |y/z| of a pixel's ray (a field of view under 179.98 degrees): intrinsics whose
   *  rays are steeper do not describe a camera, and their rays are not valid for the renderer. */
  static constexpr double kMaxRaySlope = 1e4;

  /** @brief A camera with the given intrinsics at `pose`. */
  static DepthCamera pinhole(double fx, double fy, double cx, double cy, int width, int height,
                             const Pose& pose = Pose());

  /**
   * @brief A camera at `eye` looking at `target`, image x axis horizontal (world z up).
   * @param horizontal_fov_rad full horizontal field of view, in (0, pi)
   */
  static DepthCamera lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, int width, int height,
                            double horizontal_fov_rad);

  /** @brief Empty when usable, else a message naming the field ("fx is 0, must be > 0"): finite
   *  positive focal lengths, every pixel's ray within kMaxRaySlope, the size within kMaxSize, the
   *  pose a rotation with its position within InputCheck::kMaxCoordinate. */
  std::string validate() const;

  /** @brief Direction of pixel (u, v)'s ray in the optical frame, with z = 1. */
  Eigen::Vector3d pixelRay(double u, double v) const
  {
    return Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0);
  }
};

}  // namespace core
}  // namespace physics_mapper
