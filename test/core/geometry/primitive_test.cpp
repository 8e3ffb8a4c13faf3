/**
 * @file primitive_test.cpp
 * @brief Primitive: factories, volumes, radii and type names.
 */
#include "physics_mapper/core/geometry/primitive.h"

#include <gtest/gtest.h>

#include <cmath>

namespace physics_mapper
{
namespace core
{
namespace
{
TEST(PrimitiveTest, FactoriesSetTypeDimensionsAndPose)
{
  const Pose pose = Pose::fromXyzRpy(0.1, 0.2, 0.3, 0, 0, 0.5);
  const Primitive b = Primitive::box(0.1, 0.2, 0.3, pose);
  EXPECT_EQ(b.type, Primitive::Type::kBox);
  EXPECT_TRUE(b.dimensions.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(b.pose.position.isApprox(pose.position));
  EXPECT_NEAR(angularDistance(b.pose.orientation, pose.orientation), 0.0, 1e-9);

  const Primitive s = Primitive::sphere(0.05);
  EXPECT_EQ(s.type, Primitive::Type::kSphere);
  EXPECT_DOUBLE_EQ(s.dimensions.x(), 0.05);
  EXPECT_TRUE(s.pose.position.isZero());

  const Primitive c = Primitive::cylinder(0.03, 0.12);
  EXPECT_EQ(c.type, Primitive::Type::kCylinder);
  EXPECT_DOUBLE_EQ(c.dimensions.x(), 0.03);
  EXPECT_DOUBLE_EQ(c.dimensions.y(), 0.12);

  const Primitive k = Primitive::capsule(0.02, 0.1);
  EXPECT_EQ(k.type, Primitive::Type::kCapsule);
  EXPECT_DOUBLE_EQ(k.dimensions.x(), 0.02);
  EXPECT_DOUBLE_EQ(k.dimensions.y(), 0.1);
}

TEST(PrimitiveTest, Volumes)
{
  EXPECT_NEAR(Primitive::box(0.1, 0.2, 0.3).volume(), 0.006, 1e-15);
  EXPECT_NEAR(Primitive::sphere(0.05).volume(), 4.0 / 3.0 * M_PI * std::pow(0.05, 3), 1e-15);
  EXPECT_NEAR(Primitive::cylinder(0.03, 0.12).volume(), M_PI * 0.03 * 0.03 * 0.12, 1e-15);
  // Capsule: cylindrical part plus two hemispheres.
  EXPECT_NEAR(Primitive::capsule(0.02, 0.1).volume(), M_PI * 0.02 * 0.02 * 0.1 + 4.0 / 3.0 * M_PI * std::pow(0.02, 3),
              1e-15);
}

TEST(PrimitiveTest, LocalRadius)
{
  EXPECT_NEAR(Primitive::box(0.2, 0.2, 0.2).localRadius(), std::sqrt(3.0) * 0.1, 1e-12);
  EXPECT_NEAR(Primitive::box(0.1, 0.2, 0.4).localRadius(), 0.5 * std::sqrt(0.01 + 0.04 + 0.16), 1e-12);
  EXPECT_NEAR(Primitive::sphere(0.05).localRadius(), 0.05, 1e-12);
  EXPECT_NEAR(Primitive::cylinder(0.03, 0.08).localRadius(), std::hypot(0.03, 0.04), 1e-12);
  EXPECT_NEAR(Primitive::capsule(0.02, 0.1).localRadius(), 0.05 + 0.02, 1e-12);
}

TEST(PrimitiveTest, BoundingRadiusAccountsForThePrimitivePose)
{
  // A sphere 0.3 m from the object origin: farthest point at 0.3 + r.
  EXPECT_NEAR(Primitive::sphere(0.05, Pose::fromXyzRpy(0.3, 0, 0, 0, 0, 0)).boundingRadius(), 0.35, 1e-12);
  EXPECT_NEAR(Primitive::sphere(0.05).boundingRadius(), 0.05, 1e-12);
  // A centred box: the half diagonal, whatever its orientation.
  EXPECT_NEAR(Primitive::box(0.2, 0.2, 0.2, Pose::fromXyzRpy(0, 0, 0, 0.3, 0.2, 0.1)).boundingRadius(),
              std::sqrt(3.0) * 0.1, 1e-12);
  // The bounding radius is at least the distance of the primitive's origin plus nothing less
  // than the farthest corner.
  const Primitive offset = Primitive::box(0.2, 0.2, 0.2, Pose::fromXyzRpy(0.5, 0, 0, 0, 0, 0));
  EXPECT_GE(offset.boundingRadius(), std::sqrt(0.6 * 0.6 + 0.1 * 0.1 + 0.1 * 0.1) - 1e-12);
  EXPECT_LE(offset.boundingRadius(), 0.5 + std::sqrt(3.0) * 0.1 + 1e-12);
}

TEST(PrimitiveTest, TypeNamesRoundTrip)
{
  for (Primitive::Type type :
       {Primitive::Type::kBox, Primitive::Type::kSphere, Primitive::Type::kCylinder, Primitive::Type::kCapsule})
  {
    Primitive p;
    p.type = type;
    Primitive::Type parsed = Primitive::Type::kBox;
    ASSERT_TRUE(Primitive::parseType(p.typeName(), &parsed)) << p.typeName();
    EXPECT_EQ(parsed, type);
  }
  Primitive sphere = Primitive::sphere(1.0);
  EXPECT_EQ(sphere.typeName(), "sphere");
  EXPECT_EQ(Primitive::box(1, 1, 1).typeName(), "box");
  EXPECT_EQ(Primitive::cylinder(1, 1).typeName(), "cylinder");
  EXPECT_EQ(Primitive::capsule(1, 1).typeName(), "capsule");
}

TEST(PrimitiveTest, UnknownTypeNameIsRejected)
{
  Primitive::Type type = Primitive::Type::kCapsule;
  EXPECT_FALSE(Primitive::parseType("cone", &type));
  EXPECT_FALSE(Primitive::parseType("", &type));
  EXPECT_EQ(type, Primitive::Type::kCapsule) << "a failed parse must leave the output alone";
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
