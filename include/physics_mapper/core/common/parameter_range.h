/**
 * @file parameter_range.h
 * @brief The values a numeric parameter accepts (ParameterField), and the one text form of its
 * bounds, shared by validate() messages, the README's parameter table and
 * cfg/PhysicsMapper.cfg (test/tools/parameter_lists_test.py compares them).
 */
#pragma once

#include <limits>
#include <string>

namespace physics_mapper
{
namespace core
{
/** @brief Finite values between two bounds, each closed, open or absent (infinite). */
struct ParameterRange
{
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;

  /** @brief [min, max] */
  static ParameterRange closed(double min, double max);
  /** @brief (min, max] */
  static ParameterRange aboveUpTo(double min, double max);
  /** @brief [min, +inf) */
  static ParameterRange atLeast(double min);
  /** @brief (min, +inf) */
  static ParameterRange above(double min);
  /** @brief Any finite value. */
  static ParameterRange finite();

  /** @brief Whether `value` is finite and within both bounds. */
  bool contains(double value) const;
  /** @brief Whether both bounds are finite (an interval rather than a half-line). */
  bool bounded() const;
  /** @brief "[0, 60]", "(0, 3600]", ">= 0", "> 0" or "finite"; numbers as formatBound(). */
  std::string text() const;
};

/**
 * @brief The shortest text of a bound that reads back exactly: "0.002", "3600", "1e-5" (below
 * 1e-3), "1e7" (integers from 1e5 with at most three significant digits), "2147483647".
 */
std::string formatBound(double value);

}  // namespace core
}  // namespace physics_mapper
