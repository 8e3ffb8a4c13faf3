/**
 * @file concurrent_search_test.cpp
 * @brief Two searches at once in two threads (the node's topic worker and a service call) give
 * the same results as one after the other: every ODE world steps with its own threading
 * implementation (ODE's default one is shared by all worlds of a process and not thread-safe).
 */
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "physics_mapper/core/search/configuration_search.h"
#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
SearchResult search(const Scene& scene)
{
  SearchParameters parameters;
  parameters.strategy = Strategy::kPaper;
  parameters.time_budget_sec = 600.0;
  parameters.max_configurations = 0;
  return ConfigurationSearch(scene, PhysicsParameters(), parameters).run();
}

TEST(ConcurrentSearchTest, TwoThreadsGiveTheResultsOfOne)
{
  const Scene falling = test::fallingCube(150);
  const Scene pyramid = test::pyramidScene();
  const SearchResult falling_alone = search(falling);
  const SearchResult pyramid_alone = search(pyramid);

  SearchResult falling_together;
  std::vector<SearchResult> pyramids(20);
  std::thread worker([&] { falling_together = search(falling); });
  for (SearchResult& r : pyramids)
    r = search(pyramid);
  worker.join();

  ASSERT_EQ(falling_together.trace.size(), falling_alone.trace.size());
  for (std::size_t k = 0; k < falling_alone.trace.size(); ++k)
    EXPECT_EQ(falling_together.trace[k].jitter, falling_alone.trace[k].jitter) << k;
  for (const SearchResult& r : pyramids)
  {
    EXPECT_EQ(r.selected, pyramid_alone.selected);
    EXPECT_EQ(r.jitter, pyramid_alone.jitter);
  }
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
