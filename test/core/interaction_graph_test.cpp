// Tests of InteractionGraph and BoundingBox: which objects can interact (docs/performance.md).
#include <gtest/gtest.h>

#include "physics_mapper/core/bounding_box.h"
#include "physics_mapper/core/interaction_graph.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
using test::at;

TEST(BoundingBoxTest, RotatedBoxIsBoundedExactly)
{
  const ObjectModel cube = ObjectModel::cube("c", 0.2, 1.0);
  const BoundingBox b = BoundingBox::of(cube, test::atYaw(1.0, 0.0, 0.1, M_PI / 4));
  const double half = 0.1 * std::sqrt(2.0);
  EXPECT_NEAR(b.min.x(), 1.0 - half, 1e-12);
  EXPECT_NEAR(b.max.x(), 1.0 + half, 1e-12);
  EXPECT_NEAR(b.min.z(), 0.0, 1e-12);
  EXPECT_NEAR(b.max.z(), 0.2, 1e-12);
}

TEST(BoundingBoxTest, OverlapHonoursTheMargin)
{
  const ObjectModel cube = ObjectModel::cube("c", 0.2, 1.0);
  const BoundingBox a = BoundingBox::of(cube, at(0, 0, 0.1));
  const BoundingBox b = BoundingBox::of(cube, at(0.25, 0, 0.1));  // 5 cm gap
  EXPECT_FALSE(a.overlaps(b));
  EXPECT_FALSE(a.inflated(0.02).overlaps(b.inflated(0.02)));
  EXPECT_TRUE(a.inflated(0.03).overlaps(b.inflated(0.03)));
}

TEST(InteractionGraphTest, FarApartObjectsFormSeparateClusters)
{
  Scene scene = test::cubesScene({ at(0, 0, 0.1), at(1, 0, 0.1), at(2, 0, 0.1) });
  const auto clusters = InteractionGraph::clusters(scene, PhysicsParameters().interactionMargin());
  ASSERT_EQ(clusters.size(), 3u);
  EXPECT_EQ(clusters[0], std::vector<int>{ 0 });
  EXPECT_EQ(clusters[2], std::vector<int>{ 2 });
}

TEST(InteractionGraphTest, OneNearHypothesisLinksTwoObjectsAndChainsAreTransitive)
{
  Scene scene = test::cubesScene({ at(0, 0, 0.1), at(1, 0, 0.1), at(3, 0, 0.1) });
  // Object 1 has a second hypothesis right beside object 0, object 2 one beside object 1's first.
  scene.objects[1].hypotheses.emplace_back(at(0.21, 0, 0.1), 0.5);
  scene.objects[2].hypotheses.emplace_back(at(1.21, 0, 0.1), 0.5);
  const auto clusters = InteractionGraph::clusters(scene, PhysicsParameters().interactionMargin());
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0], (std::vector<int>{ 0, 1, 2 }));
}

TEST(InteractionGraphTest, StaticWorldCouplesNothing)
{
  // Two cubes on one static block: the block never moves, so they stay independent.
  Scene scene = test::cubesScene({ at(-0.5, 0, 0.3), at(0.5, 0, 0.3) });
  StaticObject table;
  table.id = "table";
  table.primitives.push_back(Primitive::box(2.0, 1.0, 0.2));
  table.pose = at(0, 0, 0.1);
  scene.static_world.objects.push_back(table);
  EXPECT_EQ(InteractionGraph::clusters(scene, PhysicsParameters().interactionMargin()).size(), 2u);
}

TEST(InteractionGraphTest, ComponentsOfOneConfiguration)
{
  const ObjectModel cube = ObjectModel::cube("c", 0.2, 1.0);
  const std::vector<BoundingBox> boxes = { BoundingBox::of(cube, at(0, 0, 0.1)), BoundingBox::of(cube, at(0, 0, 0.3)),
                                           BoundingBox::of(cube, at(0.6, 0, 0.1)) };
  const auto components = InteractionGraph::components(boxes, PhysicsParameters().interactionMargin());
  ASSERT_EQ(components.size(), 2u);
  EXPECT_EQ(components[0], (std::vector<int>{ 0, 1 }));
  EXPECT_EQ(components[1], std::vector<int>{ 2 });
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
