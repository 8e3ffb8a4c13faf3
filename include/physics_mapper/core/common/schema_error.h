/**
 * @file schema_error.h
 * @brief The exception of the model schema: a bad value, named by its full key path.
 */
#pragma once

#include <stdexcept>
#include <string>

namespace physics_mapper
{
namespace core
{
/**
 * @brief A value of a Value tree that the schema rejects. what() is "<key>: <problem>"; the
 * adapters re-throw it in their own words (the ROS layer as "parameter <key>: <problem>").
 */
class SchemaError : public std::runtime_error
{
 public:
  /**
   * @param key full key path of the value, e.g. `/mapper/object_models/cube/primitives[0]/type`
   * @param problem what is wrong with it, e.g. "is required"
   */
  SchemaError(const std::string& key, const std::string& problem)
      : std::runtime_error(key + ": " + problem), key_(key), problem_(problem)
  {
  }

  const std::string& key() const
  {
    return key_;
  }
  const std::string& problem() const
  {
    return problem_;
  }

 private:
  std::string key_;
  std::string problem_;
};

}  // namespace core
}  // namespace physics_mapper
