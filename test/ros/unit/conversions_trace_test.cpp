// The search trace in messages: SearchNode.cluster and the -1 ranks of objects outside the
// entry's cluster (the `fast` strategy), and ConfigurationResult.node_limit_reached. A real
// core search, converted with toMsg().
#include <gtest/gtest.h>

#include "physics_mapper/core/search/configuration_search.h"
#include "physics_mapper/ros/conversions.h"

namespace physics_mapper
{
namespace
{
core::SceneObject restingCube(const std::string& id, double x)
{
  core::SceneObject object;
  object.id = id;
  object.model = core::ObjectModel::cube(id, 0.2, 1.0);
  // Two hypotheses: resting on the ground, and 2 cm into it.
  object.hypotheses.emplace_back(core::Pose(Eigen::Vector3d(x, 0.0, 0.1), Eigen::Quaterniond::Identity()), 0.4);
  object.hypotheses.emplace_back(core::Pose(Eigen::Vector3d(x, 0.0, 0.08), Eigen::Quaterniond::Identity()), 0.6);
  return object;
}

/** Two cubes 1.5 m apart: two independent clusters for `fast`. */
core::Scene twoClusterScene()
{
  core::Scene scene;
  scene.objects = {restingCube("near", 0.0), restingCube("far", 1.5)};
  return scene;
}

core::SearchParameters fastSearch(std::size_t max_configurations)
{
  core::SearchParameters search;
  search.strategy = core::Strategy::kFast;
  search.max_configurations = max_configurations;
  search.time_budget_sec = 60.0;
  return search;
}

TEST(ConversionsTrace, EachNodeNamesItsClusterAndRanksOutsideItAreMinusOne)
{
  const core::SearchResult result =
      core::ConfigurationSearch(twoClusterScene(), core::PhysicsParameters(), fastSearch(0)).run();
  ASSERT_EQ(result.clusters, 2U);
  const ConfigurationResult msg = toMsg(result, {"near", "far"}, std_msgs::Header());
  ASSERT_EQ(msg.trace.size(), result.trace.size());
  std::vector<int> per_cluster(2, 0);
  for (const SearchNode& node : msg.trace)
  {
    ASSERT_GE(node.cluster, 0);
    ASSERT_LT(node.cluster, 2);
    ++per_cluster[node.cluster];
    ASSERT_EQ(node.ranks.size(), 2U);
    // Each cube is its own cluster, in scene order: only the cluster's object has a rank.
    const int inside = node.cluster;
    const int outside = 1 - node.cluster;
    EXPECT_GE(node.ranks[inside], 0);
    EXPECT_EQ(node.ranks[outside], -1);
  }
  EXPECT_GT(per_cluster[0], 0);
  EXPECT_GT(per_cluster[1], 0);
  EXPECT_FALSE(msg.node_limit_reached);
  EXPECT_TRUE(msg.valid);
}

TEST(ConversionsTrace, NodeLimitReachedIsReported)
{
  // One configuration allowed: the most probable (both cubes 2 cm into the ground) collides.
  const core::SearchResult result =
      core::ConfigurationSearch(twoClusterScene(), core::PhysicsParameters(), fastSearch(1)).run();
  ASSERT_TRUE(result.node_limit_reached);
  const ConfigurationResult msg = toMsg(result, {"near", "far"}, std_msgs::Header());
  EXPECT_TRUE(msg.node_limit_reached);
  EXPECT_FALSE(msg.timed_out);
}

}  // namespace
}  // namespace physics_mapper
