#include "physics_mapper/core/model/object_model.h"

#include <algorithm>

namespace physics_mapper
{
namespace core
{
namespace
{
ObjectModel single(const std::string& name, const Primitive& primitive, double mass)
{
  ObjectModel model;
  model.name = name;
  model.primitives.push_back(primitive);
  model.mass = mass;
  return model;
}
}  // namespace

ObjectModel ObjectModel::box(const std::string& name, double size_x, double size_y, double size_z, double mass)
{
  return single(name, Primitive::box(size_x, size_y, size_z), mass);
}

ObjectModel ObjectModel::cube(const std::string& name, double size, double mass)
{
  return box(name, size, size, size, mass);
}

ObjectModel ObjectModel::sphere(const std::string& name, double radius, double mass)
{
  return single(name, Primitive::sphere(radius), mass);
}

ObjectModel ObjectModel::cylinder(const std::string& name, double radius, double length, double mass)
{
  return single(name, Primitive::cylinder(radius, length), mass);
}

double ObjectModel::boundingRadius() const
{
  double radius = 0.0;
  for (const Primitive& p : primitives)
    radius = std::max(radius, p.boundingRadius());
  return radius;
}

double ObjectModel::volume() const
{
  double v = 0.0;
  for (const Primitive& p : primitives)
    v += p.volume();
  return v;
}

}  // namespace core
}  // namespace physics_mapper
