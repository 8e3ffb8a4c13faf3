/**
 * @file input_error.h
 * @brief The exception for bad input: it names the object, the hypothesis and the field.
 */
#pragma once

#include <stdexcept>
#include <string>

namespace physics_mapper
{
namespace core
{
/** @brief Thrown when a value would be meaningless or would abort ODE's debug build. */
class InputError : public std::runtime_error
{
 public:
  /**
   * @param object object id (or "" when the error concerns the scene or a parameter)
   * @param hypothesis hypothesis index as given, or -1 when none applies
   * @param field the offending field, e.g. "pose.orientation" or "primitives[1].dimensions"
   * @param problem what is wrong with it
   */
  InputError(const std::string& object, int hypothesis, const std::string& field, const std::string& problem);

  const std::string& object() const
  {
    return object_;
  }
  int hypothesis() const
  {
    return hypothesis_;
  }
  const std::string& field() const
  {
    return field_;
  }
  const std::string& problem() const
  {
    return problem_;
  }

 private:
  static std::string compose(const std::string& object, int hypothesis, const std::string& field,
                             const std::string& problem);

  std::string object_;
  int hypothesis_;
  std::string field_;
  std::string problem_;
};

}  // namespace core
}  // namespace physics_mapper
