/**
 * @file primitive_tessellation.h
 * @brief Internal: a primitive as a closed triangle mesh, for the depth renderer.
 */
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "physics_mapper/core/geometry/primitive.h"

namespace physics_mapper
{
namespace core
{
/** @brief Vertices and triangles (indices into vertices), any winding. */
struct TriangleMesh
{
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<unsigned, 3>> triangles;

  /** @brief Appends `other` (indices shifted). */
  void append(const TriangleMesh& other);
};

/**
 * @brief The primitive's surface in its parent frame (its `pose` applied). Boxes are exact;
 * spheres, cylinders and capsules are revolved polygons with `segments` sides, inscribed, so
 * their depth is at most r (1 - cos(pi / segments)) too far (0.2 % of r at 48). A convex mesh
 * part only needs its own case here: its vertices and triangles as they are.
 */
TriangleMesh tessellate(const Primitive& primitive, int segments = 48);

}  // namespace core
}  // namespace physics_mapper
