#include "physics_mapper/core/common/format_number.h"

#include <sstream>

namespace physics_mapper
{
namespace core
{
std::string formatNumber(double value)
{
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace core
}  // namespace physics_mapper
