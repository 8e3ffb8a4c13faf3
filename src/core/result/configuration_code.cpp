#include "physics_mapper/core/result/configuration_code.h"

#include <algorithm>

namespace physics_mapper
{
namespace core
{
std::string ConfigurationCode::format(const std::vector<int>& ranks)
{
  const bool single_digits = std::all_of(ranks.begin(), ranks.end(), [](int rank) { return rank >= 0 && rank < 9; });
  std::string out = "C_";
  for (std::size_t i = 0; i < ranks.size(); ++i)
  {
    if (i > 0 && !single_digits)
    {
      out += ".";
    }
    out += std::to_string(ranks[i] + 1);
  }
  return out;
}

}  // namespace core
}  // namespace physics_mapper
