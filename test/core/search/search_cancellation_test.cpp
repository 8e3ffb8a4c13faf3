/**
 * @file search_cancellation_test.cpp
 * @brief SearchHooks::should_stop: a search ends at the configuration boundary after the
 * hook says stop, with the anytime result so far, in both strategies.
 */
#include <gtest/gtest.h>

#include <vector>

#include "physics_mapper/core/search/configuration_search.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
class SearchCancellationTest : public ::testing::TestWithParam<Strategy>
{
};

TEST_P(SearchCancellationTest, StopsAtTheNextConfigurationBoundary)
{
  SearchParameters search;
  search.strategy = GetParam();
  search.time_budget_sec = 600.0;
  search.max_configurations = 0;
  int calls = 0;
  // Says stop from its 5th call on. The hook is asked wherever the time budget is checked
  // (before each configuration and at every step of a settle), so the search ends within the
  // configuration that asked, after at most 5 configurations, with `cancelled` (not
  // `timed_out`: the budget of 600 s did not run out).
  SearchHooks hooks;
  hooks.should_stop = [&calls] { return ++calls >= 5; };
  const SearchResult result = ConfigurationSearch(test::fallingCube(50), PhysicsParameters(), search, hooks).run();
  EXPECT_GE(calls, 5);
  EXPECT_LE(result.configurations_tested, 5u);
  EXPECT_TRUE(result.cancelled);
  EXPECT_FALSE(result.timed_out);
  EXPECT_FALSE(result.valid);
  EXPECT_EQ(result.trace.size(), result.configurations_tested);
}

TEST_P(SearchCancellationTest, AnEmptyHookNeverStops)
{
  SearchParameters search;
  search.strategy = GetParam();
  search.time_budget_sec = 600.0;
  search.max_configurations = 0;
  const SearchResult result = ConfigurationSearch(test::fallingCube(20), PhysicsParameters(), search).run();
  EXPECT_EQ(result.configurations_tested, 20u);
  EXPECT_FALSE(result.timed_out);
  EXPECT_FALSE(result.cancelled);
}

INSTANTIATE_TEST_CASE_P(BothStrategies, SearchCancellationTest, ::testing::Values(Strategy::kPaper, Strategy::kFast));

}  // namespace
}  // namespace core
}  // namespace physics_mapper
