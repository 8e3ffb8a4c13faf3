#include "physics_mapper/core/common/input_error.h"

#include <sstream>

namespace physics_mapper
{
namespace core
{
InputError::InputError(const std::string& object, int hypothesis, const std::string& field, const std::string& problem)
    : std::runtime_error(compose(object, hypothesis, field, problem)),
      object_(object),
      hypothesis_(hypothesis),
      field_(field),
      problem_(problem)
{
}

std::string InputError::compose(const std::string& object, int hypothesis, const std::string& field,
                                const std::string& problem)
{
  std::ostringstream out;
  if (!object.empty())
    out << "object '" << object << "' ";
  if (hypothesis >= 0)
    out << "hypothesis " << hypothesis << " ";
  if (!field.empty())
    out << "field '" << field << "' ";
  out << problem;
  return out.str();
}

}  // namespace core
}  // namespace physics_mapper
