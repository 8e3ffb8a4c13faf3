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

#include "physics_mapper/core/geometry/convex_hull.h"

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

/** @brief The feature that last separated two hulls (a face of either, or an edge pair). */
struct SeparatingFeature
{
  enum class Kind
  {
    kNone,
    kFaceOfFirst,   ///< face `first` of the first hull
    kFaceOfSecond,  ///< face `first` of the second hull
    kEdges          ///< edge `first` of the first hull with edge `second` of the second
  };
  Kind kind = Kind::kNone;
  int first = -1;
  int second = -1;
};

/** @brief Options of collideHulls(); neither changes the result, only its cost. */
struct HullQuery
{
  /** Skip faces and edges that provably cannot change the answer (bounds from the other
   *  hull's centre, B's silhouette along each edge of A); false: every face and every edge
   *  pair, the plain loops the tests compare with. */
  bool prune = true;
  /** If given: tried first (a pair apart stays apart from one step to the next), and updated
   *  with the feature that separates them now, or kNone when they touch. */
  SeparatingFeature* separating_feature = nullptr;
};

/**
 * @brief Contacts between two convex polyhedra at world poses `pose_a` and `pose_b`; empty
 * when they are separated. At most `max_contacts` (>= 1) points. The contacts are the same,
 * bit for bit, whatever `query` says.
 */
std::vector<HullContact> collideHulls(const ConvexHull& a, const Eigen::Isometry3d& pose_a, const ConvexHull& b,
                                      const Eigen::Isometry3d& pose_b, int max_contacts,
                                      const HullQuery& query = HullQuery());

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
