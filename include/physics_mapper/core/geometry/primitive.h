/**
 * @file primitive.h
 * @brief A solid primitive volume (box, sphere, cylinder, capsule, convex part of a mesh) placed
 * in an object's frame.
 */
#pragma once

#include <memory>
#include <string>

#include "physics_mapper/core/geometry/convex_hull.h"
#include "physics_mapper/core/geometry/pose.h"

namespace physics_mapper
{
namespace core
{
/**
 * @brief One solid volume of an object (Sec. III-C: objects are built from the simulator's
 * common geometries). Cylinders and capsules have their axis along the primitive's local z.
 */
struct Primitive
{
  enum class Type
  {
    kBox,
    kSphere,
    kCylinder,
    kCapsule,
    kConvex  ///< one convex part of a mesh: `hull`, vertices in the primitive frame
  };

  Type type = Type::kBox;
  /** Box: full side lengths x, y, z. Sphere: (radius, -, -). Cylinder and capsule: (radius,
   *  length of the cylindrical part, -). All in metres. */
  Eigen::Vector3d dimensions = Eigen::Vector3d::Ones();
  /** Pose of the primitive in the object's frame. */
  Pose pose;
  /** Convex: the hull, shared between copies (it is never modified once built). */
  std::shared_ptr<const ConvexHull> hull;
  /** Convex part of a mesh file: the file's URI (package:// or file://), for display; empty for
   *  inline meshes. The mesh's scale is already applied to `hull`. */
  std::string mesh_resource;
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  /** Index of this part in its mesh (0 for the first, which displays the whole mesh). */
  int mesh_part = 0;

  static Primitive box(double size_x, double size_y, double size_z, const Pose& pose = Pose());
  static Primitive sphere(double radius, const Pose& pose = Pose());
  static Primitive cylinder(double radius, double length, const Pose& pose = Pose());
  static Primitive capsule(double radius, double length, const Pose& pose = Pose());
  /** @brief A convex part; `hull` must not be null. */
  static Primitive convex(std::shared_ptr<const ConvexHull> hull, const Pose& pose = Pose());

  /** @brief Solid volume (m^3). */
  double volume() const;

  /** @brief Radius of the smallest sphere about the primitive's own origin that contains it. */
  double localRadius() const;

  /** @brief Distance from the object origin to the farthest point of the primitive. */
  double boundingRadius() const;

  /** @brief Lower-case type name ("box", "sphere", "cylinder", "capsule", "convex"). */
  std::string typeName() const;

  /** @brief Parses a type name of a solid primitive (not "convex", which comes from meshes);
   *  returns false if unknown. */
  static bool parseType(const std::string& name, Type* type);
};

}  // namespace core
}  // namespace physics_mapper
