/**
 * @file trace_text_test.cpp
 * @brief metres() writes exactly what the stream the trace details were written with writes.
 */
#include "physics_mapper/core/result/internal/trace_text.h"

#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace physics_mapper
{
namespace core
{
namespace
{
std::string byStream(double v)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision(4) << v << " m";
  return out.str();
}

TEST(TraceTextTest, MetresAreTheStreamsCharacters)
{
  std::vector<double> values = {0.0,
                                -0.0,
                                1e-9,
                                0.00005,
                                0.00015,
                                0.00025,
                                0.12345,
                                0.99995,
                                1.0,
                                12.3456789,
                                -0.0312,
                                5e-5,
                                -5e-5,
                                1e10,
                                1e30,
                                1e300,
                                -1e300,
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::max()};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> depth(-0.1, 0.1);
  for (int k = 0; k < 20000; ++k)
    values.push_back(depth(rng));
  for (int k = 0; k < 2000; ++k)  // halfway cases of the fourth decimal, and their neighbours
  {
    const double half = (static_cast<double>(k) + 0.5) * 1e-4;
    values.push_back(half);
    values.push_back(std::nextafter(half, 0.0));
    values.push_back(std::nextafter(half, 1.0));
  }
  for (int k = -3000; k < 3000; ++k)  // exact binary ties of the fourth decimal: 0.03125 is "0.0312"
  {
    values.push_back(static_cast<double>(k) / 32.0);
    values.push_back(static_cast<double>(k) / 1024.0);
    values.push_back(static_cast<double>(k) / 65536.0);
  }
  values.push_back(99999999999999.99);  // just under the digit-by-digit range
  values.push_back(1e14);
  values.push_back(std::nextafter(1e14, 0.0));
  for (double v : values)
    ASSERT_EQ(metres(v), byStream(v)) << std::hexfloat << v;
  EXPECT_EQ(metres(0.0312), "0.0312 m");
  EXPECT_EQ(metres(0.03125), "0.0312 m");
  EXPECT_EQ(metres(0.09375), "0.0938 m");
  EXPECT_EQ(metres(-0.00001), "-0.0000 m");
}

TEST(TraceTextTest, CollisionDetailIsTheConcatenation)
{
  const std::string a = "003_cracker_box";
  const std::string b = "table";
  for (double depth : {0.0, 0.03125, 0.0123456, 1e20})
    EXPECT_EQ(collisionDetail(a, b, depth), "collision " + a + "/" + b + " depth " + byStream(depth));
  EXPECT_EQ(collisionDetail("a", "b", 0.001), "collision a/b depth 0.0010 m");
}

TEST(TraceTextTest, MetresIgnoreTheCLocalesDecimalPoint)
{
  // A process that set a locale with a decimal comma (printf would write "0,0312") still gets
  // the stream's characters, which follow the C++ global locale (classic here).
  const std::string before = std::setlocale(LC_NUMERIC, nullptr);
  const char* comma = nullptr;
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "C.UTF-8"})
    if (std::setlocale(LC_NUMERIC, name))
    {
      comma = name;
      break;
    }
  EXPECT_EQ(metres(0.0312), "0.0312 m") << (comma ? comma : "no other locale installed");
  EXPECT_EQ(metres(-1.25), byStream(-1.25));
  std::setlocale(LC_NUMERIC, before.c_str());
}

}  // namespace
}  // namespace core
}  // namespace physics_mapper
