#include "physics_mapper/core/result/internal/trace_text.h"

#include <locale.h>

#include <cfenv>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>

namespace physics_mapper
{
namespace core
{
std::string metres(double v)
{
  // |v| < 1e14: v * 10^4 is exact in x87's 64-bit mantissa (53 + 10 bits: 10^4 = 2^4 * 625),
  // so rounding it to the nearest integer, ties to even, is printf's correctly rounded "%.4f"
  // in the default rounding mode (other modes: snprintf), digit for digit; the sign is kept as
  // printf keeps it (-0.00001 is "-0.0000").
  static_assert(std::numeric_limits<long double>::digits >= 64, "needs 64-bit long double mantissas");
  if (std::isfinite(v) && std::fabs(v) < 1e14 && std::fegetround() == FE_TONEAREST)
  {
    const long double scaled = static_cast<long double>(std::fabs(v)) * 10000.0L;
    unsigned long long units = static_cast<unsigned long long>(scaled);     // truncated, exact
    const long double fraction = scaled - static_cast<long double>(units);  // exact
    if (fraction > 0.5L || (fraction == 0.5L && (units & 1ULL)))
      ++units;  // to nearest, ties to even
    char buffer[32];
    char* end = buffer + sizeof buffer;
    char* p = end;
    *--p = 'm';
    *--p = ' ';
    for (int k = 0; k < 4; ++k, units /= 10)
      *--p = static_cast<char>('0' + units % 10);
    *--p = '.';
    do
    {
      *--p = static_cast<char>('0' + units % 10);
      units /= 10;
    } while (units > 0);
    if (std::signbit(v))
      *--p = '-';
    return std::string(p, end);
  }
  // printf's decimal point follows LC_NUMERIC: format under the "C" locale, as the stream does.
  static const locale_t c_numeric = newlocale(LC_NUMERIC_MASK, "C", static_cast<locale_t>(0));
  char buffer[48];
  int length = -1;
  if (c_numeric != static_cast<locale_t>(0))
  {
    const locale_t previous = uselocale(c_numeric);
    length = std::snprintf(buffer, sizeof buffer, "%.4f m", v);
    uselocale(previous);
  }
  if (length > 0 && length < static_cast<int>(sizeof buffer))
    return std::string(buffer, static_cast<std::size_t>(length));
  std::ostringstream out;  // very large values (or no "C" locale object)
  out.imbue(std::locale::classic());
  out << std::fixed << std::setprecision(4) << v << " m";
  return out.str();
}

std::string collisionDetail(const std::string& first, const std::string& second, double depth)
{
  const std::string depth_text = metres(depth);
  std::string out;
  out.reserve(10 + first.size() + 1 + second.size() + 7 + depth_text.size());
  out.append("collision ").append(first).append("/").append(second).append(" depth ").append(depth_text);
  return out;
}

}  // namespace core
}  // namespace physics_mapper
