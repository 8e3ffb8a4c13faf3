#include "physics_mapper/core/search/scaled_probability.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace physics_mapper
{
namespace core
{
ScaledProbability::ScaledProbability(double mantissa, long exponent)
{
  int e = 0;
  mantissa_ = std::frexp(mantissa, &e);
  exponent_ = mantissa_ == 0.0 ? 0 : exponent + e;
}

ScaledProbability ScaledProbability::of(double p)
{
  return ScaledProbability(p, 0);
}

ScaledProbability ScaledProbability::operator/(const ScaledProbability& other) const
{
  if (other.isZero())
    return ScaledProbability(std::numeric_limits<double>::max(), 0);
  return ScaledProbability(mantissa_ / other.mantissa_, exponent_ - other.exponent_);
}

double ScaledProbability::value() const
{
  return std::ldexp(mantissa_, static_cast<int>(std::max<long>(exponent_, std::numeric_limits<int>::min() / 2)));
}

double ScaledProbability::log() const
{
  if (isZero())
    return -std::numeric_limits<double>::infinity();
  return std::log(mantissa_) + static_cast<double>(exponent_) * std::log(2.0);
}

}  // namespace core
}  // namespace physics_mapper
