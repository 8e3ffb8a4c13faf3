#include "physics_mapper/core/model/internal/bounding_box.h"

namespace physics_mapper
{
namespace core
{
BoundingBox BoundingBox::of(const ObjectModel& model, const Pose& pose)
{
  BoundingBox box;
  for (const Primitive& p : model.primitives)
  {
    const Pose world = pose * p.pose;
    Eigen::Vector3d half;
    if (p.type == Primitive::Type::kBox)
      half = world.orientation.toRotationMatrix().cwiseAbs() * (0.5 * p.dimensions);
    else
      half = Eigen::Vector3d::Constant(p.localRadius());
    BoundingBox b;
    b.min = world.position - half;
    b.max = world.position + half;
    box.extend(b);
  }
  return box;
}

BoundingBox BoundingBox::inflated(double margin) const
{
  BoundingBox b;
  b.min = min - Eigen::Vector3d::Constant(margin);
  b.max = max + Eigen::Vector3d::Constant(margin);
  return b;
}

bool BoundingBox::overlaps(const BoundingBox& other) const
{
  return (min.array() <= other.max.array()).all() && (other.min.array() <= max.array()).all();
}

void BoundingBox::extend(const BoundingBox& other)
{
  min = min.cwiseMin(other.min);
  max = max.cwiseMax(other.max);
}

}  // namespace core
}  // namespace physics_mapper
