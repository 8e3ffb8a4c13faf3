#include "physics_mapper/core/common/parameter_field.h"

#include <cmath>
#include <sstream>

namespace physics_mapper
{
namespace core
{
namespace
{
bool isNumeric(ParameterType type)
{
  return type == ParameterType::kInt || type == ParameterType::kDouble;
}

/** @brief "a", "a or b", "a, b or c". */
std::string alternatives(const std::vector<std::string>& choices)
{
  std::string out;
  for (std::size_t k = 0; k < choices.size(); ++k)
    out += (k == 0 ? "" : (k + 1 == choices.size() ? " or " : ", ")) + choices[k];
  return out;
}

std::string joined(const std::vector<std::string>& parts, const std::string& separator)
{
  std::string out;
  for (const std::string& part : parts)
    out += (out.empty() ? "" : separator) + part;
  return out;
}

std::string withAlso(std::string text, const std::string& also)
{
  if (also.empty())
    return text;
  return text.empty() ? also : text + " and " + also;
}
}  // namespace

std::string toString(ParameterType type)
{
  switch (type)
  {
    case ParameterType::kBool:
      return "bool";
    case ParameterType::kInt:
      return "int";
    case ParameterType::kDouble:
      return "double";
    case ParameterType::kString:
      return "string";
    case ParameterType::kStringList:
      return "string list";
    case ParameterType::kMap:
      return "dict";
    case ParameterType::kList:
      return "list";
  }
  return "unknown";
}

std::string ParameterSpec::requirement() const
{
  std::string text;
  if (isNumeric(type))
    text = (range.bounded() ? "in " : "") + range.text() + (unit.empty() ? "" : " " + unit);
  else if (!choices.empty())
    text = alternatives(choices);
  text = withAlso(text, also);
  return note.empty() ? text : text + " (" + note + ")";
}

std::string ParameterSpec::rangeText() const
{
  std::string text;
  if (isNumeric(type))
    text = range.text();
  else if (!choices.empty())
    text = joined(choices, " | ");
  return withAlso(text, also);
}

std::string valueText(const Value& value)
{
  std::ostringstream out;
  switch (value.type())
  {
    case Value::Type::kBool:
      out << (value.asBool() ? "true" : "false");
      break;
    case Value::Type::kInt:
      out << value.asInt();
      break;
    case Value::Type::kDouble:
      out << value.asAnyNumber();
      break;
    case Value::Type::kString:
      out << "'" << value.asString() << "'";
      break;
    case Value::Type::kList:
    {
      std::vector<std::string> elements;
      for (const Value& element : value.elements())
        elements.push_back(valueText(element));
      out << "[" << joined(elements, ", ") << "]";
      break;
    }
    default:
      out << value.typeName();
  }
  return out.str();
}

std::string outOfRange(const ParameterSpec& spec, const Value& value, const std::string& separator)
{
  return spec.name + " is " + valueText(value) + separator + " must be " + spec.requirement();
}

std::int64_t integerValue(const Value& value)
{
  if (value.type() == Value::Type::kInt)
    return value.asInt();
  const double number = value.isNumber() ? value.asAnyNumber() : std::nan("");
  if (!(std::floor(number) == number && std::abs(number) < 9e18))
    throw SchemaError(value.key(),
                      "must be an integer, got " + (value.isNumber() ? valueText(value) : value.typeName()));
  return static_cast<std::int64_t>(number);
}

std::vector<std::string> stringListValue(const ParameterSpec& spec, const Value& value)
{
  std::vector<std::string> out;
  for (const Value& element : value.elements())
  {
    const std::string& text = element.asString();
    bool allowed = spec.choices.empty();
    for (const std::string& choice : spec.choices)
      allowed = allowed || choice == text;
    if (!allowed)
      throw SchemaError(element.key(), "is '" + text + "', must be " + alternatives(spec.choices));
    out.push_back(text);
  }
  return out;
}

}  // namespace core
}  // namespace physics_mapper
