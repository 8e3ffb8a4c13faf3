/**
 * @file format_number_test.cpp
 * @brief formatNumber: the text of a number in error messages, as `std::ostream <<` writes it.
 */
#include "physics_mapper/core/common/format_number.h"

#include <gtest/gtest.h>

#include <limits>

namespace physics_mapper
{
namespace core
{
namespace
{
TEST(FormatNumberTest, SixSignificantDigitsWithoutTrailingZeros)
{
  EXPECT_EQ(formatNumber(0.005), "0.005");
  EXPECT_EQ(formatNumber(2.0), "2");
  EXPECT_EQ(formatNumber(-0.25), "-0.25");
  EXPECT_EQ(formatNumber(3.14159265), "3.14159");
  EXPECT_EQ(formatNumber(0.0), "0");
}

TEST(FormatNumberTest, ExponentFormOutsideTheFixedRange)
{
  EXPECT_EQ(formatNumber(1e-6), "1e-06");
  EXPECT_EQ(formatNumber(123456789.0), "1.23457e+08");
  EXPECT_EQ(formatNumber(1e6), "1e+06");
}

TEST(FormatNumberTest, NonFiniteValues)
{
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(formatNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
