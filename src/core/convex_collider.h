/**
 * @file convex_collider.h
 * @brief Contact manifolds for convex parts (internal to the core).
 *
 * ODE's own convex colliders (libccd) return one contact per pair, which lets a stack of convex
 * parts rock, and abort in Debian's debug build when two convex geoms exactly touch. These
 * replace them for convex-convex, convex-box, convex-sphere, convex-capsule and
 * convex-cylinder: separating axes over face normals and edge pairs, then the incident face
 * clipped against the reference face (see docs/design.md, Meshes).
 */
#pragma once

#include <ode/ode.h>

#include <Eigen/Geometry>

#include <vector>

#include "physics_mapper/core/convex_hull.h"

namespace physics_mapper
{
namespace core
{
/** @brief One contact point: normal points from the second shape towards the first. */
struct HullContact
{
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double depth = 0.0;
};

/**
 * @brief Contacts between two convex polyhedra at world poses `pose_a` and `pose_b`; empty
 * when they are separated. At most `max_contacts` (>= 1) points.
 */
std::vector<HullContact> collideHulls(const ConvexHull& a, const Eigen::Isometry3d& pose_a, const ConvexHull& b,
                                      const Eigen::Isometry3d& pose_b, int max_contacts);

/** @brief Contact of a convex polyhedron with a sphere (exact); normal towards the hull. */
std::vector<HullContact> collideHullSphere(const ConvexHull& a, const Eigen::Isometry3d& pose_a,
                                           const Eigen::Vector3d& centre, double radius);

/** @brief Segments of the polygons standing in for cylinders and capsules. */
constexpr int kRoundSegments = 24;
/** @brief Latitude rings per capsule cap. */
constexpr int kCapsuleRings = 3;

/** @brief The hull of a convex geom (in the geom's frame), or null if it is not ours. */
using HullLookup = const ConvexHull* (*)(dGeomID geom);

/** @brief Installs the colliders with dSetColliderOverride (once per process, after dInitODE2). */
void registerConvexColliders(HullLookup lookup);

}  // namespace core
}  // namespace physics_mapper
