#include "physics_mapper/core/trace_text.h"

#include <clocale>
#include <cstdio>
#include <iomanip>
#include <locale.h>
#include <sstream>

namespace physics_mapper
{
namespace core
{
std::string metres(double v)
{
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

}  // namespace core
}  // namespace physics_mapper
