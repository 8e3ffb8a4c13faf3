/**
 * @file config_conversions.h
 * @brief NodeParameters <-> dynamic_reconfigure's PhysicsMapperConfig, by name: the fields of
 * NodeParameters::fields() marked reconfigurable are exactly cfg/PhysicsMapper.cfg's
 * (test/tools/parameter_lists_test.py), so nothing here names a parameter.
 */
#pragma once

#include <string>
#include <vector>

#include "physics_mapper/PhysicsMapperConfig.h"
#include "physics_mapper/ros/parameters.h"

namespace physics_mapper
{
/** @brief Writes the reconfigurable parameters of `p` into `config`. */
void toConfig(const NodeParameters& p, PhysicsMapperConfig* config);

/**
 * @brief Sets the reconfigurable parameters of `p` from `config` and validates the result.
 * @return empty when valid, else what is wrong (naming the parameter, its value and its range)
 */
std::string fromConfig(const PhysicsMapperConfig& config, NodeParameters* p);

/** @return "name = value" of every reconfigurable parameter that differs between the two */
std::vector<std::string> changedFields(const PhysicsMapperConfig& before, const PhysicsMapperConfig& after);

/**
 * @brief dynamic_reconfigure clamps a value outside the .cfg range to the range's bound before
 * the callback sees it: a changed value sitting on a bound may have been clamped.
 * @return one warning per such parameter
 */
std::vector<std::string> possiblyClamped(const PhysicsMapperConfig& before, const PhysicsMapperConfig& after);

}  // namespace physics_mapper
