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

  /** The mantissas' product renormalised as std::frexp does it: for the product of two
   *  normalised mantissas, in [0.25, 1), frexp is at most a doubling, done here inline; other
   *  values (a zero factor, non-finite ones) take the general constructor. Bit for bit the
   *  same as ScaledProbability(mantissa * mantissa, exponent + exponent). */
  ScaledProbability operator*(const ScaledProbability& other) const
  {
    const double m = mantissa_ * other.mantissa_;
    const long e = exponent_ + other.exponent_;
    if (m >= 0.5 && m < 1.0)
      return ScaledProbability(m, e, Normalised());
    if (m >= 0.25 && m < 0.5)
      return ScaledProbability(2.0 * m, e - 1, Normalised());
    return ScaledProbability(m, e);
  }
  ScaledProbability operator/(const ScaledProbability& other) const;
  bool operator<(const ScaledProbability& other) const
  {
    if (isZero() || other.isZero())
      return isZero() && !other.isZero();
    if (exponent_ != other.exponent_)
      return exponent_ < other.exponent_;
    return mantissa_ < other.mantissa_;
  }
  bool operator==(const ScaledProbability& other) const
  {
    return mantissa_ == other.mantissa_ && exponent_ == other.exponent_;
  }
  bool operator!=(const ScaledProbability& other) const
  {
    return !(*this == other);
  }
  bool operator>=(const ScaledProbability& other) const
  {
    return !(*this < other);
  }

  bool isZero() const
  {
    return mantissa_ == 0.0;
  }
  /** @brief The value as a double (0 if it underflows). */
  double value() const;
  /** @brief Natural logarithm (-inf for 0). */
  double log() const;

 private:
  ScaledProbability(double mantissa, long exponent);
  struct Normalised
  {
  };
  /** `mantissa` already in [0.5, 1). */
  ScaledProbability(double mantissa, long exponent, Normalised) : mantissa_(mantissa), exponent_(exponent) {}

  double mantissa_ = 0.5;  ///< 1 = 0.5 * 2^1
  long exponent_ = 1;
};

}  // namespace core
}  // namespace physics_mapper
