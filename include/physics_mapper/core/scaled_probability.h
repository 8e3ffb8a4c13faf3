/**
 * @file scaled_probability.h
 * @brief p(C) as a product of probabilities that neither underflows nor loses exact ties.
 */
#pragma once

namespace physics_mapper
{
namespace core
{
/**
 * @brief A non-negative number stored as mantissa * 2^exponent, mantissa in [0.5, 1) (or 0).
 *
 * Eq. (3) multiplies one probability per object: fifty weights of 1e-7 underflow a double.
 * Scaling by powers of two is exact, so a product kept this way rounds exactly like the plain
 * double product would (where that does not underflow): equal products stay equal and ties are
 * then broken by ranks, as the report's order of Fig. 4 needs.
 */
class ScaledProbability
{
public:
  ScaledProbability() = default;
  /** @param p a finite number >= 0 */
  static ScaledProbability of(double p);

  ScaledProbability operator*(const ScaledProbability& other) const;
  ScaledProbability operator/(const ScaledProbability& other) const;
  bool operator<(const ScaledProbability& other) const;
  bool operator==(const ScaledProbability& other) const
  {
    return mantissa_ == other.mantissa_ && exponent_ == other.exponent_;
  }
  bool operator!=(const ScaledProbability& other) const { return !(*this == other); }
  bool operator>=(const ScaledProbability& other) const { return !(*this < other); }

  bool isZero() const { return mantissa_ == 0.0; }
  /** @brief The value as a double (0 if it underflows). */
  double value() const;
  /** @brief Natural logarithm (-inf for 0). */
  double log() const;

private:
  ScaledProbability(double mantissa, long exponent);

  double mantissa_ = 0.5;  ///< 1 = 0.5 * 2^1
  long exponent_ = 1;
};

}  // namespace core
}  // namespace physics_mapper
