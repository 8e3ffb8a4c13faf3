// NodeParameters <-> PhysicsMapperConfig by name (dynamic_reconfigure; no roscore needed).
#include "physics_mapper/ros/config_conversions.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace physics_mapper
{
namespace
{
bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

TEST(ConfigConversions, TheNodesDefaultsAreTheCfgDefaults)
{
  PhysicsMapperConfig config = PhysicsMapperConfig::__getMin__();
  toConfig(NodeParameters(), &config);
  const PhysicsMapperConfig& defaults = PhysicsMapperConfig::__getDefault__();
  EXPECT_TRUE(changedFields(defaults, config).empty()) << ::testing::PrintToString(changedFields(defaults, config));
  EXPECT_TRUE(config.jitter_bound);
  EXPECT_EQ(config.selection, "min_jitter");
}

TEST(ConfigConversions, RoundTrip)
{
  NodeParameters p;
  p.search.time_budget_sec = 2.5;
  p.search.max_configurations = 77;
  p.search.strategy = core::Strategy::kPaper;
  p.search.jitter_bound = false;
  p.physics.settle_time_sec = 0.25;
  PhysicsMapperConfig config;
  toConfig(p, &config);
  EXPECT_EQ(config.time_budget_sec, 2.5);
  EXPECT_EQ(config.max_configurations, 77);
  EXPECT_EQ(config.strategy, "paper");
  NodeParameters back;
  EXPECT_EQ(fromConfig(config, &back), "");
  EXPECT_EQ(back.search.time_budget_sec, 2.5);
  EXPECT_EQ(back.search.max_configurations, 77u);
  EXPECT_EQ(back.search.strategy, core::Strategy::kPaper);
  EXPECT_FALSE(back.search.jitter_bound);
  EXPECT_EQ(back.physics.settle_time_sec, 0.25);
  // Only the reconfigurable parameters are taken from the configuration.
  EXPECT_EQ(back.physics.time_step_sec, NodeParameters().physics.time_step_sec);
}

TEST(ConfigConversions, RefusedValuesAreNamed)
{
  PhysicsMapperConfig config;
  toConfig(NodeParameters(), &config);
  config.max_configurations = -3;
  NodeParameters p;
  EXPECT_EQ(fromConfig(config, &p), "max_configurations is -3, must be in [0, 2147483647] (0: no limit)");
  toConfig(NodeParameters(), &config);
  config.selection = "best";
  EXPECT_EQ(fromConfig(config, &p), "selection is 'best', must be min_jitter, max_probability or best_fit");
  toConfig(NodeParameters(), &config);
  config.settle_time_sec = 0.001;  // below the 2 ms step
  EXPECT_TRUE(contains(fromConfig(config, &p),
                       "time_step_sec is 0.002, must be in [1e-5, 0.05] s and <= "
                       "settle_time_sec"))
      << fromConfig(config, &p);
  toConfig(NodeParameters(), &config);
  config.time_budget_sec = 0.0;  // on the .cfg's closed bound, refused by the node
  EXPECT_TRUE(contains(fromConfig(config, &p), "time_budget_sec is 0, must be in (0, 3600] s"));
}

TEST(ConfigConversions, ChangesAndClampsAreSaid)
{
  PhysicsMapperConfig before;
  toConfig(NodeParameters(), &before);
  PhysicsMapperConfig after = before;
  after.time_budget_sec = PhysicsMapperConfig::__getMax__().time_budget_sec;
  after.jitter_bound = false;
  after.strategy = "paper";
  const std::vector<std::string> changed = changedFields(before, after);
  EXPECT_EQ(changed,
            (std::vector<std::string>{"jitter_bound = false", "strategy = 'paper'", "time_budget_sec = 3600"}));
  const std::vector<std::string> clamped = possiblyClamped(before, after);
  ASSERT_EQ(clamped.size(), 1u);
  EXPECT_TRUE(contains(clamped[0], "time_budget_sec = 3600 is a bound of its range [0, 3600]")) << clamped[0];
  EXPECT_TRUE(possiblyClamped(before, before).empty());
}

}  // namespace
}  // namespace physics_mapper
