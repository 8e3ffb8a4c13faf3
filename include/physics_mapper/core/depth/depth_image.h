/**
 * @file depth_image.h
 * @brief An observed depth image in metres, row-major, with invalid pixels marked.
 */
#pragma once

#include <string>
#include <vector>

#include "physics_mapper/core/depth/depth_camera.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief Depth along the optical axis (m) per pixel, row-major from the top-left. A pixel is
 * invalid (no measurement) when it is not finite or not > 0, as REP 118 marks missing depth.
 */
struct DepthImage
{
  int width = 0;
  int height = 0;
  std::vector<float> depth;  ///< width * height values, metres

  /** @brief Whether a value is a measurement. */
  static bool isValid(float d)
  {
    return d > 0.0F && d < kInvalidAbove;
  }

  /** @brief Values at or above this (m) count as invalid (catches +inf). */
  static constexpr float kInvalidAbove = 1e6F;

  /** @brief Value at column u, row v. */
  float at(int u, int v) const
  {
    return depth[static_cast<std::size_t>(v) * width + u];
  }

  /** @brief Number of valid pixels. */
  std::size_t validCount() const;

  /**
   * @brief Empty when the image fits `camera` and holds at least one measurement, else a
   * message naming the field ("width is 320 but the camera's is 640").
   */
  std::string validate(const DepthCamera& camera) const;
};

}  // namespace core
}  // namespace physics_mapper
