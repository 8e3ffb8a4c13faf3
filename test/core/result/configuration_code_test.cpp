// The one formatter of configuration codes (Fig. 4's C_111). The Python twin,
// physics_mapper_demo.configuration_code, is tested against the same examples
// (test/demo/demo_perception_test.py).
#include "physics_mapper/core/result/configuration_code.h"

#include <gtest/gtest.h>

namespace physics_mapper
{
namespace core
{
TEST(ConfigurationCodeTest, OneBasedRanksRunTogetherOrJoinedByDotsFromTen)
{
  EXPECT_EQ(ConfigurationCode::format({0, 0, 0}), "C_111");
  EXPECT_EQ(ConfigurationCode::format({0, 3, 3}), "C_144");
  EXPECT_EQ(ConfigurationCode::format({8}), "C_9");
  EXPECT_EQ(ConfigurationCode::format({0, 9, 1}), "C_1.10.2");  // "C_1102" would be ambiguous
  EXPECT_EQ(ConfigurationCode::format({}), "C_");
}

}  // namespace core
}  // namespace physics_mapper
