#include "physics_mapper/core/model/static_world.h"

#include <cmath>

namespace physics_mapper
{
namespace core
{
StaticObject StaticObject::squareHoleBlock(const std::string& id, double outer_size, double hole_size, double height,
                                           const Pose& pose)
{
  // Four walls around a square hole (Fig. 3): two full-length walls along x, two short ones
  // closing the sides. The frame sits at the bottom centre, so the walls span z in [0, height].
  StaticObject block;
  block.id = id;
  block.pose = pose;
  const double wall = 0.5 * (outer_size - hole_size);
  const double offset = 0.5 * (hole_size + wall);
  const double z = 0.5 * height;
  block.primitives.push_back(
      Primitive::box(outer_size, wall, height, Pose(Eigen::Vector3d(0, offset, z), Eigen::Quaterniond::Identity())));
  block.primitives.push_back(
      Primitive::box(outer_size, wall, height, Pose(Eigen::Vector3d(0, -offset, z), Eigen::Quaterniond::Identity())));
  block.primitives.push_back(
      Primitive::box(wall, hole_size, height, Pose(Eigen::Vector3d(offset, 0, z), Eigen::Quaterniond::Identity())));
  block.primitives.push_back(
      Primitive::box(wall, hole_size, height, Pose(Eigen::Vector3d(-offset, 0, z), Eigen::Quaterniond::Identity())));
  return block;
}

StaticObject StaticObject::vGroove(const std::string& id, double slope_rad, double face_length, double width,
                                   double thickness, const Pose& pose)
{
  // Two slabs whose upper faces are inclined by +-slope and meet on the x axis (Fig. 7). A slab
  // is a box rotated about x; its upper face centre sits at distance face_length / 2 from the
  // axis along the face, and its centre half a thickness below that face.
  StaticObject groove;
  groove.id = id;
  groove.pose = pose;
  for (int side = -1; side <= 1; side += 2)
  {
    const double angle = side * slope_rad;  // face rises away from the axis on both sides
    const Eigen::Quaterniond q(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()));
    const Eigen::Vector3d along = q * Eigen::Vector3d(0, side, 0);  // up the face, away from the axis
    const Eigen::Vector3d normal = q * Eigen::Vector3d(0, 0, 1);    // face normal
    const Eigen::Vector3d centre = along * (0.5 * face_length) - normal * (0.5 * thickness);
    groove.primitives.push_back(Primitive::box(width, face_length, thickness, Pose(centre, q)));
  }
  return groove;
}

}  // namespace core
}  // namespace physics_mapper
