/**
 * @file depth_test_images.h
 * @brief Depth images computed analytically, independently of the renderer (header only):
 * ray / box slabs, ray / sphere and ray / plane, over a pinhole camera, with seeded noise.
 */
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "physics_mapper/core/depth/depth_camera.h"
#include "physics_mapper/core/depth/depth_image.h"
#include "physics_mapper/core/geometry/pose.h"

namespace physics_mapper
{
namespace core
{
namespace test
{
constexpr double kMiss = std::numeric_limits<double>::infinity();

/** @brief Pixel (u, v)'s ray in the world frame; its direction has optical-axis component 1. */
inline void pixelRay(const DepthCamera& c, int u, int v, Eigen::Vector3d* origin, Eigen::Vector3d* direction)
{
  *origin = c.pose.position;
  *direction = c.pose.orientation.normalized() * Eigen::Vector3d((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
}

/** @brief First t > 0 where the ray enters a box (full sizes `size`, centred at `pose`). */
inline double boxHit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Pose& pose, const Eigen::Vector3d& size)
{
  const Eigen::Matrix3d rt = pose.orientation.normalized().toRotationMatrix().transpose();
  const Eigen::Vector3d lo = rt * (o - pose.position), ld = rt * d;
  double t0 = 0.0, t1 = kMiss;
  for (int a = 0; a < 3; ++a)
  {
    const double h = 0.5 * size[a];
    if (std::abs(ld[a]) < 1e-15)
    {
      if (std::abs(lo[a]) > h)
        return kMiss;
      continue;
    }
    double ta = (-h - lo[a]) / ld[a], tb = (h - lo[a]) / ld[a];
    if (ta > tb)
      std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 && t0 > 0.0 ? t0 : kMiss;
}

inline double sphereHit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& centre, double r)
{
  const Eigen::Vector3d oc = o - centre;
  const double a = d.squaredNorm(), b = oc.dot(d), c = oc.squaredNorm() - r * r;
  const double disc = b * b - a * c;
  if (disc < 0.0)
    return kMiss;
  const double t = (-b - std::sqrt(disc)) / a;
  return t > 0.0 ? t : kMiss;
}

inline double planeHit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double height)
{
  if (std::abs(d.z()) < 1e-15)
    return kMiss;
  const double t = (height - o.z()) / d.z();
  return t > 0.0 ? t : kMiss;
}

/** @brief A box or a sphere for analyticImage(). */
struct AnalyticShape
{
  bool sphere = false;
  Pose pose;
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  ///< box sizes, or (radius, -, -)
};

/** @brief The exact depth image of shapes over the ground plane z = 0 (0 where nothing is hit). */
inline DepthImage analyticImage(const DepthCamera& camera, const std::vector<AnalyticShape>& shapes, bool ground = true)
{
  DepthImage image;
  image.width = camera.width;
  image.height = camera.height;
  image.depth.assign(static_cast<std::size_t>(camera.width) * camera.height, 0.0F);
  for (int v = 0; v < camera.height; ++v)
    for (int u = 0; u < camera.width; ++u)
    {
      Eigen::Vector3d o, d;
      pixelRay(camera, u, v, &o, &d);
      double t = ground ? planeHit(o, d, 0.0) : kMiss;
      for (const AnalyticShape& s : shapes)
        t = std::min(t, s.sphere ? sphereHit(o, d, s.pose.position, s.size.x()) : boxHit(o, d, s.pose, s.size));
      image.depth[static_cast<std::size_t>(v) * camera.width + u] = std::isfinite(t) ? static_cast<float>(t) : 0.0F;
    }
  return image;
}

/**
 * @brief Noise of a consumer depth sensor, roughly: Gaussian with sigma growing with the square
 * of the depth (sigma_1m at 1 m), and a share of pixels missing (0).
 */
inline void addNoise(DepthImage* image, double sigma_1m, double missing, unsigned seed)
{
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (float& d : image->depth)
  {
    if (d <= 0.0F)
      continue;
    if (uniform(rng) < missing)
      d = 0.0F;
    else
      d = static_cast<float>(d + sigma_1m * d * d * gauss(rng));
  }
}

}  // namespace test
}  // namespace core
}  // namespace physics_mapper
