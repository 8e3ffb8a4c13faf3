#include "physics_mapper/ros/config_conversions.h"

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/config_tools.h>

#include <map>

#include "physics_mapper/core/common/format_number.h"
#include "physics_mapper/core/common/schema_error.h"
#include "physics_mapper/ros/conversions.h"

namespace physics_mapper
{
namespace
{
using core::ParameterType;
using core::Value;
using ConfigValues = std::map<std::string, Value>;

/** @brief Every parameter of `config` by name, each keyed by its name. */
ConfigValues valuesOf(const PhysicsMapperConfig& config)
{
  dynamic_reconfigure::Config msg;
  config.__toMessage__(msg);
  ConfigValues values;
  for (const dynamic_reconfigure::BoolParameter& b : msg.bools)
    values[b.name] = Value::boolean(b.value, b.name);
  for (const dynamic_reconfigure::IntParameter& i : msg.ints)
    values[i.name] = Value::integer(i.value, i.name);
  for (const dynamic_reconfigure::DoubleParameter& d : msg.doubles)
    values[d.name] = Value::number(d.value, d.name);
  for (const dynamic_reconfigure::StrParameter& s : msg.strs)
    values[s.name] = Value::string(s.value, s.name);
  return values;
}

/** @brief `value` as dynamic_reconfigure's entry `name` of a parameter of type `type`. */
void append(const std::string& name, ParameterType type, const Value& value, dynamic_reconfigure::Config* msg)
{
  using dynamic_reconfigure::ConfigTools;
  if (type == ParameterType::kBool)
    ConfigTools::appendParameter(*msg, name, value.asBool());
  else if (type == ParameterType::kInt)
    ConfigTools::appendParameter(*msg, name, static_cast<int>(value.asInt()));
  else if (type == ParameterType::kDouble)
    ConfigTools::appendParameter(*msg, name, value.asAnyNumber());
  else
    ConfigTools::appendParameter(*msg, name, value.asString());
}

/** @brief "0.5", "'fast'", "true": how the node's log shows a value. */
std::string shown(const Value& value)
{
  if (value.isNumber())
    return core::formatNumber(value.asAnyNumber());
  if (value.isString())
    return "'" + value.asString() + "'";
  return value.asBool() ? "true" : "false";
}
}  // namespace

void toConfig(const NodeParameters& p, PhysicsMapperConfig* config)
{
  dynamic_reconfigure::Config msg;
  for (const core::ParameterField<NodeParameters>& field : NodeParameters::fields().fields())
  {
    if (field.spec().reconfigurable)
      append(field.name(), field.spec().type, field.get(p), &msg);
  }
  for (const auto& description : PhysicsMapperConfig::__getParamDescriptions__())
    description->fromMessage(msg, *config);
}

std::string fromConfig(const PhysicsMapperConfig& config, NodeParameters* p)
{
  const ConfigValues values = valuesOf(config);
  for (const core::ParameterField<NodeParameters>& field : NodeParameters::fields().fields())
  {
    const auto value = values.find(field.name());
    if (!field.spec().reconfigurable || value == values.end())
      continue;
    try
    {
      field.set(value->second, p);
    }
    catch (const core::SchemaError& error)
    {
      return error.key() + " " + error.problem();
    }
  }
  return p->validate("");
}

std::vector<std::string> changedFields(const PhysicsMapperConfig& before, const PhysicsMapperConfig& after)
{
  const ConfigValues old_values = valuesOf(before);
  const ConfigValues new_values = valuesOf(after);
  std::vector<std::string> changed;
  for (const auto& entry : new_values)
  {
    const auto old_value = old_values.find(entry.first);
    if (old_value == old_values.end() || old_value->second != entry.second)
      changed.push_back(entry.first + " = " + shown(entry.second));
  }
  return changed;
}

std::vector<std::string> possiblyClamped(const PhysicsMapperConfig& before, const PhysicsMapperConfig& after)
{
  const ConfigValues old_values = valuesOf(before);
  const ConfigValues lows = valuesOf(PhysicsMapperConfig::__getMin__());
  const ConfigValues highs = valuesOf(PhysicsMapperConfig::__getMax__());
  std::vector<std::string> warnings;
  for (const auto& entry : valuesOf(after))
  {
    const Value& value = entry.second;
    const Value& lo = lows.at(entry.first);
    const Value& hi = highs.at(entry.first);
    if (!value.isNumber() || value == old_values.at(entry.first) || (value != lo && value != hi))
      continue;
    warnings.push_back(entry.first + " = " + shown(value) + " is a bound of its range [" + shown(lo) + ", " +
                       shown(hi) + "]: dynamic_reconfigure clamps a value beyond it to the bound");
  }
  return warnings;
}

}  // namespace physics_mapper
