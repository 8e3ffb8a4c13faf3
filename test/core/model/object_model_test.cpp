/**
 * @file object_model_test.cpp
 * @brief ObjectModel: factories, volume and bounding radius (used to turn angles into lengths).
 */
#include "physics_mapper/core/model/object_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace physics_mapper
{
namespace core
{
namespace
{
TEST(ObjectModelTest, CubeFactory)
{
  const ObjectModel cube = ObjectModel::cube("cube", 0.2, 1.5);
  EXPECT_EQ(cube.name, "cube");
  EXPECT_DOUBLE_EQ(cube.mass, 1.5);
  ASSERT_EQ(cube.primitives.size(), 1u);
  EXPECT_EQ(cube.primitives[0].type, Primitive::Type::kBox);
  EXPECT_TRUE(cube.primitives[0].dimensions.isApprox(Eigen::Vector3d(0.2, 0.2, 0.2)));
  EXPECT_TRUE(cube.primitives[0].pose.position.isZero()) << "the cube's frame is its centre";
  EXPECT_NEAR(cube.volume(), 0.008, 1e-15);
  EXPECT_NEAR(cube.boundingRadius(), std::sqrt(3.0) * 0.1, 1e-12);
}

TEST(ObjectModelTest, BoxSphereCylinderFactories)
{
  const ObjectModel box = ObjectModel::box("b", 0.1, 0.2, 0.4, 2.0);
  ASSERT_EQ(box.primitives.size(), 1u);
  EXPECT_TRUE(box.primitives[0].dimensions.isApprox(Eigen::Vector3d(0.1, 0.2, 0.4)));
  EXPECT_DOUBLE_EQ(box.mass, 2.0);

  const ObjectModel sphere = ObjectModel::sphere("s", 0.05, 0.5);
  ASSERT_EQ(sphere.primitives.size(), 1u);
  EXPECT_EQ(sphere.primitives[0].type, Primitive::Type::kSphere);
  EXPECT_NEAR(sphere.boundingRadius(), 0.05, 1e-12);
  EXPECT_NEAR(sphere.volume(), 4.0 / 3.0 * M_PI * 1.25e-4, 1e-15);

  const ObjectModel can = ObjectModel::cylinder("c", 0.035, 0.12, 0.35);
  ASSERT_EQ(can.primitives.size(), 1u);
  EXPECT_EQ(can.primitives[0].type, Primitive::Type::kCylinder);
  EXPECT_NEAR(can.boundingRadius(), std::hypot(0.035, 0.06), 1e-12);
}

TEST(ObjectModelTest, CompoundVolumeAndRadius)
{
  // A dumbbell: two spheres at +-0.2 on x joined by a bar.
  ObjectModel model;
  model.name = "dumbbell";
  model.primitives.push_back(Primitive::sphere(0.05, Pose::fromXyzRpy(0.2, 0, 0, 0, 0, 0)));
  model.primitives.push_back(Primitive::sphere(0.05, Pose::fromXyzRpy(-0.2, 0, 0, 0, 0, 0)));
  model.primitives.push_back(Primitive::box(0.3, 0.02, 0.02));
  EXPECT_NEAR(model.volume(), 2 * 4.0 / 3.0 * M_PI * 1.25e-4 + 0.3 * 0.02 * 0.02, 1e-15);
  EXPECT_NEAR(model.boundingRadius(), 0.25, 1e-12) << "farthest point of the farthest primitive";
}

TEST(ObjectModelTest, DefaultsArePhysical)
{
  const ObjectModel model;
  EXPECT_GT(model.mass, 0.0);
  EXPECT_GE(model.friction, 0.0);
  for (float c : model.color)
  {
    EXPECT_GE(c, 0.0F);
    EXPECT_LE(c, 1.0F);
  }
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
