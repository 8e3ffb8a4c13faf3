#include "physics_mapper/core/common/parameter_range.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace physics_mapper
{
namespace core
{
namespace
{
/** @brief `value` printed with printf's `format` at the smallest precision in [0, 17] that
 *  reads back exactly (17 always does). */
std::string shortest(double value, const char* format)
{
  char text[64];
  for (int precision = 0; precision <= 17; ++precision)
  {
    std::snprintf(text, sizeof(text), format, precision, value);
    if (std::strtod(text, nullptr) == value)
      break;
  }
  return text;
}

/** @brief "1.50e-05" as "1.5e-5": no trailing zeros in the mantissa, no '+' nor leading zeros
 *  in the exponent. */
std::string compactExponent(const std::string& text)
{
  const std::size_t e = text.find('e');
  std::string mantissa = text.substr(0, e);
  if (mantissa.find('.') != std::string::npos)
  {
    mantissa.erase(mantissa.find_last_not_of('0') + 1);
    if (mantissa.back() == '.')
      mantissa.pop_back();
  }
  const int exponent = std::atoi(text.c_str() + e + 1);
  return mantissa + "e" + std::to_string(exponent);
}
}  // namespace

ParameterRange ParameterRange::closed(double min, double max)
{
  ParameterRange r;
  r.min = min;
  r.max = max;
  return r;
}

ParameterRange ParameterRange::aboveUpTo(double min, double max)
{
  ParameterRange r = closed(min, max);
  r.min_open = true;
  return r;
}

ParameterRange ParameterRange::atLeast(double min)
{
  ParameterRange r;
  r.min = min;
  return r;
}

ParameterRange ParameterRange::above(double min)
{
  ParameterRange r = atLeast(min);
  r.min_open = true;
  return r;
}

ParameterRange ParameterRange::finite()
{
  return ParameterRange();
}

bool ParameterRange::contains(double value) const
{
  if (!std::isfinite(value))
    return false;
  const bool above_min = min_open ? value > min : value >= min;
  const bool below_max = max_open ? value < max : value <= max;
  return above_min && below_max;
}

bool ParameterRange::bounded() const
{
  return std::isfinite(min) && std::isfinite(max);
}

std::string ParameterRange::text() const
{
  if (bounded())
    return (min_open ? "(" : "[") + formatBound(min) + ", " + formatBound(max) + (max_open ? ")" : "]");
  if (std::isfinite(min))
    return (min_open ? "> " : ">= ") + formatBound(min);
  if (std::isfinite(max))
    return (max_open ? "< " : "<= ") + formatBound(max);
  return "finite";
}

std::string formatBound(double value)
{
  const double magnitude = std::abs(value);
  if (value != 0.0 && magnitude < 1e-3)
    return compactExponent(shortest(value, "%.*e"));
  if (std::floor(value) == value && magnitude < 1e17)
  {
    const std::string exponent = shortest(value, "%.*e");
    const std::size_t digits = exponent.find('e') - (exponent.find('.') == std::string::npos ? 0 : 1);
    if (magnitude >= 1e5 && digits <= 3)
      return compactExponent(exponent);
    char text[32];
    std::snprintf(text, sizeof(text), "%.0f", value);
    return text;
  }
  const std::string text = shortest(value, "%.*g");
  return text.find('e') == std::string::npos ? text : compactExponent(text);
}

}  // namespace core
}  // namespace physics_mapper
