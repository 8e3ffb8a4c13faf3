/**
 * @file parameter_list.h
 * @brief The one list of a settings struct's parameters (ParameterField), in the order they
 * are checked: validate() and load() read it, and so does every front-end that names them.
 */
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "physics_mapper/core/common/parameter_field.h"
#include "physics_mapper/core/common/value.h"

namespace physics_mapper
{
namespace core
{
template <class Owner>
class ParameterList
{
 public:
  using Check = std::function<std::string(const Owner&)>;

  /** @param separator between a value and its requirement in messages ("x is 0, must be > 0") */
  explicit ParameterList(std::string separator = ",") : separator_(std::move(separator)) {}

  /** @brief Adds a parameter, checked by validate() in the order added. */
  ParameterList& add(const ParameterField<Owner>& field)
  {
    fields_.push_back(field);
    const std::string separator = separator_;
    checks_.push_back([field, separator](const Owner& owner) { return field.check(owner, separator); });
    return *this;
  }

  /** @brief Adds a check of several parameters: empty, or the whole message. */
  ParameterList& check(Check check)
  {
    checks_.push_back(std::move(check));
    return *this;
  }

  /** @brief Adds every parameter of `inner` under its own name, for the struct member
   *  `member`; the member is checked as `inner` checks it, with its messages. */
  template <class Inner>
  ParameterList& nest(Inner Owner::*member, const ParameterList<Inner>& inner)
  {
    std::vector<std::string> names;
    for (const ParameterField<Inner>& field : inner.fields())
      names.push_back(field.name());
    return nest(member, inner, names);
  }

  /** @brief As nest() above, exposing only the parameters `names` of `inner` (in that order);
   *  the member is still checked as a whole. @throws std::logic_error for a name not in it */
  template <class Inner>
  ParameterList& nest(Inner Owner::*member, const ParameterList<Inner>& inner, const std::vector<std::string>& names)
  {
    for (const std::string& name : names)
      fields_.push_back(inner.get(name).lifted(member));
    const auto shared = std::make_shared<ParameterList<Inner>>(inner);
    checks_.push_back([shared, member](const Owner& owner) { return shared->validate(owner.*member); });
    return *this;
  }

  /** @brief Marks the parameters `names` as changeable at run time. @throws std::logic_error */
  ParameterList& reconfigurable(const std::vector<std::string>& names)
  {
    for (const std::string& name : names)
      mutableGet(name).reconfigurable();
    return *this;
  }

  const std::vector<ParameterField<Owner>>& fields() const
  {
    return fields_;
  }

  /** @brief The parameter `name`, or nullptr. */
  const ParameterField<Owner>* find(const std::string& name) const
  {
    for (const ParameterField<Owner>& field : fields_)
      if (field.name() == name)
        return &field;
    return nullptr;
  }

  /** @brief The parameter `name`. @throws std::logic_error when there is none */
  const ParameterField<Owner>& get(const std::string& name) const
  {
    const ParameterField<Owner>* field = find(name);
    if (field == nullptr)
      throw std::logic_error("no parameter '" + name + "' in this list");
    return *field;
  }

  /** @brief Empty when every check passes, else the message of the first that fails, naming
   *  the parameter, its value and what it must be. */
  std::string validate(const Owner& owner) const
  {
    for (const Check& check : checks_)
    {
      std::string problem = check(owner);
      if (!problem.empty())
        return problem;
    }
    return std::string();
  }

  /** @brief Sets every parameter that the map `values` has (a YAML namespace, a JSON object);
   *  the others keep their values. Unknown keys are ignored. Does not validate.
   *  @throws SchemaError naming the key of a value of the wrong type */
  void load(const Value& values, Owner* owner) const
  {
    if (values.isNull())
      return;
    values.members();  // throws unless a map
    for (const ParameterField<Owner>& field : fields_)
      if (values.has(field.name()))
        field.set(values[field.name()], owner);
  }

 private:
  ParameterField<Owner>& mutableGet(const std::string& name)
  {
    for (ParameterField<Owner>& field : fields_)
      if (field.name() == name)
        return field;
    throw std::logic_error("no parameter '" + name + "' in this list");
  }

  std::string separator_;
  std::vector<ParameterField<Owner>> fields_;
  std::vector<Check> checks_;
};

}  // namespace core
}  // namespace physics_mapper
