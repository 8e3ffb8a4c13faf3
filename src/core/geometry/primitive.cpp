#include "physics_mapper/core/geometry/primitive.h"

#include <cmath>
#include <utility>

namespace physics_mapper
{
namespace core
{
namespace
{
Primitive make(Primitive::Type type, const Eigen::Vector3d& dimensions, const Pose& pose)
{
  Primitive p;
  p.type = type;
  p.dimensions = dimensions;
  p.pose = pose;
  return p;
}
}  // namespace

Primitive Primitive::box(double size_x, double size_y, double size_z, const Pose& pose)
{
  return make(Type::kBox, Eigen::Vector3d(size_x, size_y, size_z), pose);
}

Primitive Primitive::sphere(double radius, const Pose& pose)
{
  return make(Type::kSphere, Eigen::Vector3d(radius, 0.0, 0.0), pose);
}

Primitive Primitive::cylinder(double radius, double length, const Pose& pose)
{
  return make(Type::kCylinder, Eigen::Vector3d(radius, length, 0.0), pose);
}

Primitive Primitive::capsule(double radius, double length, const Pose& pose)
{
  return make(Type::kCapsule, Eigen::Vector3d(radius, length, 0.0), pose);
}

Primitive Primitive::convex(std::shared_ptr<const ConvexHull> hull, const Pose& pose)
{
  Primitive p = make(Type::kConvex, Eigen::Vector3d::Zero(), pose);
  p.hull = std::move(hull);
  return p;
}

double Primitive::volume() const
{
  const double r = dimensions.x();
  switch (type)
  {
    case Type::kBox:
      return dimensions.x() * dimensions.y() * dimensions.z();
    case Type::kSphere:
      return 4.0 / 3.0 * M_PI * r * r * r;
    case Type::kCylinder:
      return M_PI * r * r * dimensions.y();
    case Type::kCapsule:
      return M_PI * r * r * dimensions.y() + 4.0 / 3.0 * M_PI * r * r * r;
    case Type::kConvex:
      return hull ? hull->volume : 0.0;
  }
  return 0.0;
}

double Primitive::localRadius() const
{
  const double r = dimensions.x();
  switch (type)
  {
    case Type::kBox:
      return 0.5 * dimensions.norm();
    case Type::kSphere:
      return r;
    case Type::kCylinder:
      return std::hypot(r, 0.5 * dimensions.y());
    case Type::kCapsule:
      return r + 0.5 * dimensions.y();
    case Type::kConvex:
      return hull ? hull->radiusAbout(Eigen::Vector3d::Zero()) : 0.0;
  }
  return 0.0;
}

double Primitive::boundingRadius() const
{
  return pose.position.norm() + localRadius();
}

std::string Primitive::typeName() const
{
  switch (type)
  {
    case Type::kBox:
      return "box";
    case Type::kSphere:
      return "sphere";
    case Type::kCylinder:
      return "cylinder";
    case Type::kCapsule:
      return "capsule";
    case Type::kConvex:
      return "convex";
  }
  return "unknown";
}

bool Primitive::parseType(const std::string& name, Type* type)
{
  if (name == "box")
    *type = Type::kBox;
  else if (name == "sphere")
    *type = Type::kSphere;
  else if (name == "cylinder")
    *type = Type::kCylinder;
  else if (name == "capsule")
    *type = Type::kCapsule;
  else
    return false;
  return true;
}

}  // namespace core
}  // namespace physics_mapper
