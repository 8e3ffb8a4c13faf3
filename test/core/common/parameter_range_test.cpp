/**
 * @file parameter_range_test.cpp
 * @brief ParameterRange: which values it accepts, and the one text of its bounds.
 */
#include "physics_mapper/core/common/parameter_range.h"

#include <gtest/gtest.h>

#include <limits>

namespace physics_mapper
{
namespace core
{
namespace
{
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

TEST(ParameterRangeTest, BoundsAreClosedOpenOrAbsent)
{
  const ParameterRange closed = ParameterRange::closed(0.0, 60.0);
  EXPECT_TRUE(closed.contains(0.0));
  EXPECT_TRUE(closed.contains(60.0));
  EXPECT_FALSE(closed.contains(60.5));
  const ParameterRange budget = ParameterRange::aboveUpTo(0.0, 3600.0);
  EXPECT_FALSE(budget.contains(0.0));
  EXPECT_TRUE(budget.contains(1e-9));
  EXPECT_TRUE(budget.contains(3600.0));
  EXPECT_TRUE(ParameterRange::atLeast(0.0).contains(1e300));
  EXPECT_FALSE(ParameterRange::atLeast(0.0).contains(-1e-300));
  EXPECT_FALSE(ParameterRange::above(0.0).contains(0.0));
  EXPECT_TRUE(ParameterRange::finite().contains(-1e300));
}

TEST(ParameterRangeTest, NoRangeAcceptsNanOrInfinity)
{
  for (const ParameterRange& range : {ParameterRange::finite(), ParameterRange::atLeast(0.0)})
  {
    EXPECT_FALSE(range.contains(kNan));
    EXPECT_FALSE(range.contains(kInf));
    EXPECT_FALSE(range.contains(-kInf));
  }
}

TEST(ParameterRangeTest, Text)
{
  EXPECT_EQ(ParameterRange::closed(1e-5, 1.0).text(), "[1e-5, 1]");
  EXPECT_EQ(ParameterRange::aboveUpTo(0.0, 3600.0).text(), "(0, 3600]");
  EXPECT_EQ(ParameterRange::atLeast(0.0).text(), ">= 0");
  EXPECT_EQ(ParameterRange::above(0.0).text(), "> 0");
  EXPECT_EQ(ParameterRange::finite().text(), "finite");
  EXPECT_TRUE(ParameterRange::closed(-1.0, 1.0).bounded());
  EXPECT_FALSE(ParameterRange::atLeast(0.0).bounded());
}

TEST(ParameterRangeTest, BoundsAreWrittenShortAndExact)
{
  EXPECT_EQ(formatBound(0.0), "0");
  EXPECT_EQ(formatBound(0.5), "0.5");
  EXPECT_EQ(formatBound(0.002), "0.002");
  EXPECT_EQ(formatBound(0.001), "0.001");
  EXPECT_EQ(formatBound(1e-4), "1e-4");
  EXPECT_EQ(formatBound(1e-5), "1e-5");
  EXPECT_EQ(formatBound(2.5e-5), "2.5e-5");
  EXPECT_EQ(formatBound(3600.0), "3600");
  EXPECT_EQ(formatBound(10000.0), "10000");
  EXPECT_EQ(formatBound(-1000.0), "-1000");
  EXPECT_EQ(formatBound(1e5), "1e5");
  EXPECT_EQ(formatBound(1e7), "1e7");
  EXPECT_EQ(formatBound(1e9), "1e9");
  EXPECT_EQ(formatBound(2147483647.0), "2147483647");
  EXPECT_EQ(formatBound(4294967295.0), "4294967295");
  EXPECT_EQ(formatBound(1.5e6), "1.5e6");
  EXPECT_EQ(formatBound(0.1), "0.1");
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
