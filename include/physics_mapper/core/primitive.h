/**
 * @file primitive.h
 * @brief A solid primitive volume (box, sphere, cylinder, capsule) placed in an object's frame.
 */
#pragma once

#include <string>

#include "physics_mapper/core/pose.h"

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
    kCapsule
  };

  Type type = Type::kBox;
  /** Box: full side lengths x, y, z. Sphere: (radius, -, -). Cylinder and capsule: (radius,
   *  length of the cylindrical part, -). All in metres. */
  Eigen::Vector3d dimensions = Eigen::Vector3d::Ones();
  /** Pose of the primitive in the object's frame. */
  Pose pose;

  static Primitive box(double size_x, double size_y, double size_z, const Pose& pose = Pose());
  static Primitive sphere(double radius, const Pose& pose = Pose());
  static Primitive cylinder(double radius, double length, const Pose& pose = Pose());
  static Primitive capsule(double radius, double length, const Pose& pose = Pose());

  /** @brief Solid volume (m^3). */
  double volume() const;

  /** @brief Radius of the smallest sphere about the primitive's own origin that contains it. */
  double localRadius() const;

  /** @brief Distance from the object origin to the farthest point of the primitive. */
  double boundingRadius() const;

  /** @brief Lower-case type name ("box", "sphere", "cylinder", "capsule"). */
  std::string typeName() const;

  /** @brief Parses a type name; returns false if unknown. */
  static bool parseType(const std::string& name, Type* type);
};

}  // namespace core
}  // namespace physics_mapper
