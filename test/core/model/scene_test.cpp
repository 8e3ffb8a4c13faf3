/**
 * @file scene_test.cpp
 * @brief Scene: the number of configurations M_1 * ... * M_N.
 */
#include "physics_mapper/core/model/scene.h"

#include <gtest/gtest.h>

#include <limits>

#include "test_scenes.h"

namespace physics_mapper
{
namespace core
{
namespace
{
TEST(SceneTest, ConfigurationCountIsTheProductOfHypothesisCounts)
{
  const Scene scene = test::farApartScene({{0.5, 0.3}, {0.4, 0.3, 0.2}, {1.0}, {0.1, 0.2, 0.3, 0.4}});
  EXPECT_DOUBLE_EQ(scene.configurationCount(), 2.0 * 3.0 * 1.0 * 4.0);
}

TEST(SceneTest, ConfigurationCountSaturates)
{
  // 200 objects with 100 hypotheses each: 1e400 configurations, beyond a double.
  Scene scene;
  std::vector<Hypothesis> hypotheses(100, Hypothesis(test::at(0, 0, 0.1), 0.01));
  for (int i = 0; i < 200; ++i)
  {
    scene.objects.push_back(test::cubeObject("c" + std::to_string(i), hypotheses));
  }
  EXPECT_EQ(scene.configurationCount(), std::numeric_limits<double>::max());
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
