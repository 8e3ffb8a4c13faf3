/**
 * @file physics_mapper_parameters.cpp
 * @brief Prints the node's parameter list (NodeParameters::fields()) as one JSON array: per
 * parameter its name, type, unit, range (as text and as bounds), choices, note, description,
 * whether dynamic_reconfigure may change it, and its default (a default-constructed
 * NodeParameters). test/tools/parameter_lists_test.py checks cfg/PhysicsMapper.cfg,
 * config/default.yaml and the README's parameter table against it.
 *
 * Usage: physics_mapper_parameters > parameters.json (needs no roscore)
 */
#include <cmath>
#include <iostream>

#include "json_value.h"
#include "physics_mapper/ros/parameters.h"

namespace
{
using nlohmann::json;

/** @brief A finite bound, or null for an absent one. */
json bound(double value)
{
  return std::isfinite(value) ? json(value) : json(nullptr);
}

json describe(const physics_mapper::core::ParameterField<physics_mapper::NodeParameters>& field,
              const physics_mapper::NodeParameters& defaults)
{
  const physics_mapper::core::ParameterSpec& spec = field.spec();
  json out{{"name", spec.name},
           {"type", physics_mapper::core::toString(spec.type)},
           {"unit", spec.unit},
           {"range", spec.rangeText()},
           {"choices", spec.choices},
           {"note", spec.note},
           {"description", spec.description},
           {"reconfigurable", spec.reconfigurable},
           {"default", physics_mapper::tools::valueToJson(field.get(defaults))}};
  if (spec.type == physics_mapper::core::ParameterType::kInt ||
      spec.type == physics_mapper::core::ParameterType::kDouble)
  {
    out["min"] = bound(spec.range.min);
    out["max"] = bound(spec.range.max);
    out["min_open"] = spec.range.min_open;
    out["max_open"] = spec.range.max_open;
  }
  return out;
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc > 1)
  {
    std::cerr << "usage: " << argv[0] << " > parameters.json (the node's parameters as JSON)\n";
    return 2;
  }
  const physics_mapper::NodeParameters defaults;
  json list = json::array();
  for (const auto& field : physics_mapper::NodeParameters::fields().fields())
    list.push_back(describe(field, defaults));
  std::cout << list.dump(2) << "\n";
  return 0;
}
