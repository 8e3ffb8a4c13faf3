/**
 * @file bounding_box_test.cpp
 * @brief BoundingBox: world-frame boxes of objects at hypotheses (what decides which objects can
 * interact at all), checked against the primitives' own geometry.
 */
#include "physics_mapper/core/model/internal/bounding_box.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;

TEST(BoundingBoxTest, EmptyBoxOverlapsNothing)
{
  const BoundingBox empty;
  BoundingBox unit;
  unit.min = Eigen::Vector3d::Zero();
  unit.max = Eigen::Vector3d::Ones();
  EXPECT_FALSE(empty.overlaps(unit));
  EXPECT_FALSE(unit.overlaps(empty));
  BoundingBox grown = empty;
  grown.extend(unit);
  EXPECT_EQ(grown.min, unit.min);
  EXPECT_EQ(grown.max, unit.max);
}

TEST(BoundingBoxTest, AxisAlignedCube)
{
  const BoundingBox box = BoundingBox::of(ObjectModel::cube("c", 0.2, 1.0), at(1.0, -2.0, 0.1));
  EXPECT_TRUE(box.min.isApprox(Eigen::Vector3d(0.9, -2.1, 0.0), 1e-12));
  EXPECT_TRUE(box.max.isApprox(Eigen::Vector3d(1.1, -1.9, 0.2), 1e-12));
}

TEST(BoundingBoxTest, YawedCubeGrows)
{
  const BoundingBox box = BoundingBox::of(ObjectModel::cube("c", 0.2, 1.0), test::atYaw(0, 0, 0, M_PI / 4));
  const double half = 0.1 * std::sqrt(2.0);
  EXPECT_NEAR(box.max.x(), half, 1e-12);
  EXPECT_NEAR(box.max.y(), half, 1e-12);
  EXPECT_NEAR(box.max.z(), 0.1, 1e-12);
  EXPECT_NEAR(box.min.x(), -half, 1e-12);
}

TEST(BoundingBoxTest, ContainsEveryCornerOfRotatedCompoundsAndIsTightForBoxes)
{
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ObjectModel model;
  model.name = "compound";
  model.primitives.push_back(Primitive::box(0.3, 0.1, 0.05, Pose::fromXyzRpy(0.2, 0, 0, 0.1, 0.2, 0.3)));
  model.primitives.push_back(Primitive::box(0.05, 0.2, 0.1, Pose::fromXyzRpy(-0.1, 0.1, 0.05, 0.5, 0, 0)));
  for (int trial = 0; trial < 100; ++trial)
  {
    const Pose pose = Pose::fromXyzRpy(u(rng), u(rng), u(rng), 3 * u(rng), 3 * u(rng), 3 * u(rng));
    const BoundingBox box = BoundingBox::of(model, pose);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
    for (const Primitive& p : model.primitives)
    {
      for (int corner = 0; corner < 8; ++corner)
      {
        const Eigen::Vector3d local(((corner & 1) ? 0.5 : -0.5) * p.dimensions.x(),
                                    ((corner & 2) ? 0.5 : -0.5) * p.dimensions.y(),
                                    ((corner & 4) ? 0.5 : -0.5) * p.dimensions.z());
        const Eigen::Vector3d world = (pose * p.pose).transformPoint(local);
        lo = lo.cwiseMin(world);
        hi = hi.cwiseMax(world);
      }
    }
    EXPECT_TRUE(box.min.isApprox(lo, 1e-9)) << box.min.transpose() << " vs " << lo.transpose();
    EXPECT_TRUE(box.max.isApprox(hi, 1e-9)) << box.max.transpose() << " vs " << hi.transpose();
  }
}

TEST(BoundingBoxTest, RoundPrimitivesAreContained)
{
  ObjectModel model;
  model.name = "round";
  model.primitives.push_back(Primitive::sphere(0.05, at(0.3, 0, 0)));
  model.primitives.push_back(Primitive::cylinder(0.03, 0.2, Pose::fromXyzRpy(0, 0, 0, 0.7, 0.2, 0)));
  model.primitives.push_back(Primitive::capsule(0.02, 0.1, Pose::fromXyzRpy(0, -0.2, 0, 0, 1.2, 0)));
  const Pose pose = Pose::fromXyzRpy(0.5, 0.5, 1.0, 0.3, -0.4, 2.0);
  const BoundingBox box = BoundingBox::of(model, pose);
  // Sample points of every primitive's surface: all inside the box.
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const Primitive& p : model.primitives)
  {
    const Pose frame = pose * p.pose;
    for (int k = 0; k < 200; ++k)
    {
      Eigen::Vector3d local;
      const double r = p.dimensions.x();
      if (p.type == Primitive::Type::kSphere)
      {
        local = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * r;
      }
      else
      {
        const double angle = std::atan2(n(rng), n(rng));
        const double z = std::uniform_real_distribution<double>(-0.5, 0.5)(rng) * p.dimensions.y();
        local = Eigen::Vector3d(r * std::cos(angle), r * std::sin(angle), z);
        if (p.type == Primitive::Type::kCapsule)
        {
          local.z() += (z >= 0 ? r : -r) * 0.999;  // onto the caps
        }
      }
      const Eigen::Vector3d world = frame.transformPoint(local);
      EXPECT_TRUE((world.array() >= box.min.array() - 1e-12).all() && (world.array() <= box.max.array() + 1e-12).all())
          << p.typeName() << " point " << world.transpose();
    }
  }
}

TEST(BoundingBoxTest, OverlapsIncludesTouchingAndInflationGrowsEverySide)
{
  BoundingBox a;
  a.min = Eigen::Vector3d(0, 0, 0);
  a.max = Eigen::Vector3d(1, 1, 1);
  BoundingBox b;
  b.min = Eigen::Vector3d(1, 0, 0);  // touching face
  b.max = Eigen::Vector3d(2, 1, 1);
  EXPECT_TRUE(a.overlaps(b));
  EXPECT_TRUE(b.overlaps(a));
  b.min.x() = 1.05;
  b.max.x() = 2.0;
  EXPECT_FALSE(a.overlaps(b));
  EXPECT_FALSE(a.inflated(0.02).overlaps(b.inflated(0.02)));
  EXPECT_TRUE(a.inflated(0.03).overlaps(b.inflated(0.03)));
  const BoundingBox g = a.inflated(0.5);
  EXPECT_TRUE(g.min.isApprox(Eigen::Vector3d::Constant(-0.5)));
  EXPECT_TRUE(g.max.isApprox(Eigen::Vector3d::Constant(1.5)));
  // Separated along one axis only is enough.
  BoundingBox c;
  c.min = Eigen::Vector3d(0.2, 0.2, 3.0);
  c.max = Eigen::Vector3d(0.8, 0.8, 4.0);
  EXPECT_FALSE(a.overlaps(c));
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
