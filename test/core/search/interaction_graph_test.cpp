// Tests of InteractionGraph and BoundingBox: which objects can interact (docs/performance.md).
#include "physics_mapper/core/search/internal/interaction_graph.h"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <random>

#include "physics_mapper/core/model/internal/bounding_box.h"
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
  Scene scene = test::cubesScene({at(0, 0, 0.1), at(1, 0, 0.1), at(2, 0, 0.1)});
  const auto clusters = InteractionGraph::clusters(scene, PhysicsParameters().interactionMargin());
  ASSERT_EQ(clusters.size(), 3u);
  EXPECT_EQ(clusters[0], std::vector<int>{0});
  EXPECT_EQ(clusters[2], std::vector<int>{2});
}

TEST(InteractionGraphTest, OneNearHypothesisLinksTwoObjectsAndChainsAreTransitive)
{
  Scene scene = test::cubesScene({at(0, 0, 0.1), at(1, 0, 0.1), at(3, 0, 0.1)});
  // Object 1 has a second hypothesis right beside object 0, object 2 one beside object 1's first.
  scene.objects[1].hypotheses.emplace_back(at(0.21, 0, 0.1), 0.5);
  scene.objects[2].hypotheses.emplace_back(at(1.21, 0, 0.1), 0.5);
  const auto clusters = InteractionGraph::clusters(scene, PhysicsParameters().interactionMargin());
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0], (std::vector<int>{0, 1, 2}));
}

TEST(InteractionGraphTest, StaticWorldCouplesNothing)
{
  // Two cubes on one static block: the block never moves, so they stay independent.
  Scene scene = test::cubesScene({at(-0.5, 0, 0.3), at(0.5, 0, 0.3)});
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
  const std::vector<BoundingBox> boxes = {BoundingBox::of(cube, at(0, 0, 0.1)), BoundingBox::of(cube, at(0, 0, 0.3)),
                                          BoundingBox::of(cube, at(0.6, 0, 0.1))};
  const auto components = InteractionGraph::components(boxes, PhysicsParameters().interactionMargin());
  ASSERT_EQ(components.size(), 2u);
  EXPECT_EQ(components[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(components[1], std::vector<int>{2});
}

/** All-pairs reference: the definition of clusters() and components(), by union-find. */
std::vector<std::vector<int>> referenceGroups(int n, const std::function<bool(int, int)>& linked)
{
  std::vector<int> label(n);
  for (int i = 0; i < n; ++i)
    label[i] = i;
  bool changed = true;
  while (changed)
  {
    changed = false;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (i != j && linked(i, j) && label[j] > label[i])
        {
          label[j] = label[i];
          changed = true;
        }
  }
  std::map<int, std::vector<int>> by_label;
  for (int i = 0; i < n; ++i)
    by_label[label[i]].push_back(i);
  std::vector<std::vector<int>> out;
  for (auto& entry : by_label)
    out.push_back(entry.second);
  return out;
}

Scene randomScatter(unsigned seed, int objects, int hypotheses, double extent)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, extent);
  Scene scene;
  for (int i = 0; i < objects; ++i)
  {
    std::vector<Hypothesis> h;
    const double cx = u(rng), cy = u(rng);
    for (int m = 0; m < hypotheses; ++m)
      h.emplace_back(test::atYaw(cx + 0.1 * u(rng), cy + 0.1 * u(rng), 0.05, u(rng)), 1.0);
    scene.objects.push_back(test::cubeObject("o" + std::to_string(i), h, 0.05 + 0.02 * (i % 3)));
  }
  return scene;
}

TEST(InteractionGraphTest, SweepAndPruneEqualsAllPairs)
{
  const double margin = 0.021;
  for (unsigned seed = 1; seed <= 20; ++seed)
  {
    const Scene scene = randomScatter(seed, 40, 1 + seed % 5, 1.0 + 0.1 * seed);
    const int n = static_cast<int>(scene.objects.size());
    std::vector<std::vector<BoundingBox>> boxes(n);
    for (int i = 0; i < n; ++i)
      for (const Hypothesis& h : scene.objects[i].hypotheses)
        boxes[i].push_back(BoundingBox::of(scene.objects[i].model, h.pose).inflated(margin));
    const auto expected = referenceGroups(n,
                                          [&](int i, int j)
                                          {
                                            for (const auto& a : boxes[i])
                                              for (const auto& b : boxes[j])
                                                if (a.overlaps(b))
                                                  return true;
                                            return false;
                                          });
    bool cut = true;
    EXPECT_EQ(InteractionGraph::clusters(scene, margin, nullptr, &cut), expected) << seed;
    EXPECT_FALSE(cut);

    std::vector<BoundingBox> chosen(n);
    for (int i = 0; i < n; ++i)
      chosen[i] = BoundingBox::of(scene.objects[i].model, scene.objects[i].hypotheses[0].pose);
    EXPECT_EQ(InteractionGraph::components(chosen, margin),
              referenceGroups(
                  n, [&](int i, int j) { return chosen[i].inflated(margin).overlaps(chosen[j].inflated(margin)); }))
        << seed;
    const auto neighbours = InteractionGraph::neighbours(chosen);
    for (int i = 0; i < n; ++i)
    {
      std::vector<int> want;
      for (int j = i + 1; j < n; ++j)
        if (chosen[i].overlaps(chosen[j]))
          want.push_back(j);
      EXPECT_EQ(neighbours[i], want) << seed << " object " << i;
    }
  }
}

TEST(InteractionGraphTest, AnExpiredDeadlineOnlyMergesClusters)
{
  // Past the deadline the pairs left are linked on their hulls: each exact cluster lies inside
  // one cluster of the cut graph (merging is exact, only slower), and the cut is reported.
  const double margin = 0.021;
  const Scene scene = randomScatter(7, 60, 5, 2.0);
  const auto exact = InteractionGraph::clusters(scene, margin);
  const Deadline expired(Deadline::Clock::now(), 0.0);
  bool cut = false;
  const auto coarse = InteractionGraph::clusters(scene, margin, &expired, &cut);
  EXPECT_TRUE(cut);
  EXPECT_LT(coarse.size(), exact.size()) << "this scene has hulls that meet without boxes that do";
  std::map<int, std::size_t> where;
  for (std::size_t k = 0; k < coarse.size(); ++k)
    for (int i : coarse[k])
      where[i] = k;
  for (const auto& cluster : exact)
    for (int i : cluster)
      EXPECT_EQ(where[i], where[cluster.front()]);
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
