/**
 * @file static_world_test.cpp
 * @brief Static compounds of the report: the block with a square hole (Fig. 3) and the V-groove
 * (Fig. 7). Their geometry is checked point by point, independently of ODE.
 */
#include "physics_mapper/core/model/static_world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
/** @brief Whether a world point lies inside a box or sphere primitive of a static object. */
bool inside(const StaticObject& object, const Eigen::Vector3d& world_point)
{
  for (const auto& primitive : object.primitives)
  {
    const Pose frame = object.pose * primitive.pose;
    const Eigen::Vector3d p = frame.inverse().transformPoint(world_point);
    if (primitive.type == Primitive::Type::kBox)
    {
      if (std::abs(p.x()) <= primitive.dimensions.x() / 2 && std::abs(p.y()) <= primitive.dimensions.y() / 2 &&
          std::abs(p.z()) <= primitive.dimensions.z() / 2)
      {
        return true;
      }
    }
    else if (primitive.type == Primitive::Type::kSphere)
    {
      if (p.norm() <= primitive.dimensions.x())
      {
        return true;
      }
    }
  }
  return false;
}

TEST(StaticWorldTest, DefaultWorldIsAGroundPlaneAtZero)
{
  const StaticWorld world;
  EXPECT_TRUE(world.ground_plane);
  EXPECT_DOUBLE_EQ(world.ground_height, 0.0);
  EXPECT_TRUE(world.objects.empty());
}

TEST(StaticWorldTest, SquareHoleBlockIsFourBoxesAroundAHole)
{
  const StaticObject block = StaticObject::squareHoleBlock("block", 0.2, 0.05, 0.1);
  EXPECT_EQ(block.id, "block");
  ASSERT_EQ(block.primitives.size(), 4u);
  double volume = 0.0;
  for (const auto& p : block.primitives)
  {
    EXPECT_EQ(p.type, Primitive::Type::kBox);
    volume += p.volume();
  }
  EXPECT_NEAR(volume, (0.2 * 0.2 - 0.05 * 0.05) * 0.1, 1e-12) << "the walls neither overlap nor leave gaps";
  // Frame at the bottom centre, hole along z.
  EXPECT_FALSE(inside(block, Eigen::Vector3d(0, 0, 0.05)));
  EXPECT_FALSE(inside(block, Eigen::Vector3d(0.024, -0.024, 0.01)));
  EXPECT_FALSE(inside(block, Eigen::Vector3d(0.0, 0.0, 0.099)));
  EXPECT_TRUE(inside(block, Eigen::Vector3d(0.03, 0, 0.05)));
  EXPECT_TRUE(inside(block, Eigen::Vector3d(0, -0.09, 0.05)));
  EXPECT_TRUE(inside(block, Eigen::Vector3d(0.09, 0.09, 0.001)));
  EXPECT_TRUE(inside(block, Eigen::Vector3d(-0.09, 0.09, 0.099)));
  EXPECT_FALSE(inside(block, Eigen::Vector3d(0.03, 0, 0.101))) << "height is 0.1 from the bottom";
  EXPECT_FALSE(inside(block, Eigen::Vector3d(0.03, 0, -0.001)));
  EXPECT_FALSE(inside(block, Eigen::Vector3d(0.101, 0, 0.05))) << "outer side 0.2";
}

TEST(StaticWorldTest, SquareHoleBlockFollowsItsPose)
{
  const Pose pose = Pose::fromXyzRpy(1.0, 2.0, 0.5, 0, 0, M_PI / 4);
  const StaticObject block = StaticObject::squareHoleBlock("block", 0.2, 0.05, 0.1, pose);
  EXPECT_TRUE(block.pose.position.isApprox(pose.position));
  EXPECT_FALSE(inside(block, pose.transformPoint(Eigen::Vector3d(0, 0, 0.05))));
  EXPECT_TRUE(inside(block, pose.transformPoint(Eigen::Vector3d(0.05, 0.0, 0.05))));
}

TEST(StaticWorldTest, VGrooveMinimumIsTheFrameOriginLineAlongX)
{
  const double slope = 0.3;
  const double face = 0.4;
  const StaticObject groove = StaticObject::vGroove("groove", slope, face, 0.3, 0.05);
  EXPECT_EQ(groove.id, "groove");
  ASSERT_GE(groove.primitives.size(), 2u);
  const double eps = 1e-3;
  for (double x : {-0.14, 0.0, 0.14})
  {
    // Just above the minimum: free (what lies under the meeting line is not specified).
    EXPECT_FALSE(inside(groove, Eigen::Vector3d(x, 0.0, eps))) << x;
    // Along both faces the upper surface is z = |y| tan(slope).
    for (double y : {0.05, 0.15, 0.3})
    {
      for (double sign : {-1.0, 1.0})
      {
        const double z = y * std::tan(slope);
        EXPECT_FALSE(inside(groove, Eigen::Vector3d(x, sign * y, z + eps))) << x << " " << sign * y;
        EXPECT_TRUE(inside(groove, Eigen::Vector3d(x, sign * y, z - eps))) << x << " " << sign * y;
      }
    }
  }
  // Extent along x is the width; the face reaches face_length along the slope.
  EXPECT_FALSE(inside(groove, Eigen::Vector3d(0.16, 0.1, 0.1 * std::tan(slope) - eps)));
  const double end = face * std::cos(slope);
  EXPECT_FALSE(inside(groove, Eigen::Vector3d(0.0, end + 0.01, end * std::tan(slope) - eps)));
}

TEST(StaticWorldTest, VGrooveFollowsItsPose)
{
  const Pose pose = Pose::fromXyzRpy(0.5, -0.3, 0.2, 0, 0, 0);
  const StaticObject groove = StaticObject::vGroove("groove", 0.3, 0.4, 0.3, 0.05, pose);
  const double y = 0.1;
  const double z = y * std::tan(0.3);
  EXPECT_FALSE(inside(groove, Eigen::Vector3d(0.5, -0.3, 0.2 + 1e-3)));
  EXPECT_FALSE(inside(groove, Eigen::Vector3d(0.5, -0.3 + y, 0.2 + z + 1e-3)));
  EXPECT_TRUE(inside(groove, Eigen::Vector3d(0.5, -0.3 + y, 0.2 + z - 1e-3)));
  EXPECT_TRUE(inside(groove, Eigen::Vector3d(0.5, -0.3 - y, 0.2 + z - 1e-3)));
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
