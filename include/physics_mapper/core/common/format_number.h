/**
 * @file format_number.h
 * @brief How a number reads in every error message of the core and the ROS layer.
 */
#pragma once

#include <string>

namespace physics_mapper
{
namespace core
{
/**
 * @brief `value` as `std::ostream <<` writes it with default flags (6 significant digits, %g
 * style): "0.005", "1e-06", "1.23457e+08", "nan", "-inf". Messages that tests and users match
 * depend on this text; it must not change.
 */
std::string formatNumber(double value);

}  // namespace core
}  // namespace physics_mapper
