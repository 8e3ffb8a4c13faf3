/**
 * @file parameter_field.h
 * @brief One parameter of a settings struct, written once: its name, type, unit, range,
 * description and how to read and write it as a core::Value. The default is the struct's own
 * in-class initialiser, read from a default-constructed struct.
 *
 * Every front-end reads these fields: validate() (ParameterList), the node's parameter loading
 * and dynamic_reconfigure mapping, the batch solver's JSON, and the physics_mapper_parameters
 * dump that test/tools/parameter_lists_test.py checks cfg/PhysicsMapper.cfg,
 * config/default.yaml and the README's parameter table against.
 */
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "physics_mapper/core/common/parameter_range.h"
#include "physics_mapper/core/common/schema_error.h"
#include "physics_mapper/core/common/value.h"

namespace physics_mapper
{
namespace core
{
/** @brief The kind of value a parameter takes, as YAML, JSON and dynamic_reconfigure see it. */
enum class ParameterType
{
  kBool,
  kInt,
  kDouble,
  kString,
  kStringList,
  kMap,  ///< a dictionary checked by its own schema (object_models)
  kList  ///< a list checked by its own schema (static_world)
};

/** @brief "bool", "int", "double", "string", "string list", "dict" or "list". */
std::string toString(ParameterType type);

/** @brief What a parameter is, without the struct it lives in. */
struct ParameterSpec
{
  std::string name;
  ParameterType type = ParameterType::kDouble;
  /** SI unit of a number ("m", "s", "Hz", ...); empty when unitless. */
  std::string unit;
  /** Accepted values of a number. */
  ParameterRange range;
  /** Accepted values of a string, or of each element of a string list; empty: any. */
  std::vector<std::string> choices;
  /** A condition on other parameters or on the text, e.g. "<= settle_time_sec". */
  std::string also;
  /** What special values mean, e.g. "0: no limit"; shown after the requirement. */
  std::string note;
  std::string description;
  /** Whether it may change while the node runs (dynamic_reconfigure, cfg/PhysicsMapper.cfg). */
  bool reconfigurable = false;

  /** @brief What a value must be: "in [0, 60] s and <= x (0: none)", "latest or stamp". */
  std::string requirement() const;
  /** @brief The accepted values as the README's table gives them: "[0, 60]", "(0, 3600] and
   *  <= x", "latest | stamp"; empty when any value of the type is accepted. */
  std::string rangeText() const;
};

/** @brief A value as messages show it: 0.5, 7, true, 'text', [a, b]. */
std::string valueText(const Value& value);

/** @brief "<name> is <value><separator> must be <requirement>". */
std::string outOfRange(const ParameterSpec& spec, const Value& value, const std::string& separator);

/** @brief The integer in `value` (an integer, or an integral number). @throws SchemaError */
std::int64_t integerValue(const Value& value);

/** @brief The strings of a list, each one of `spec.choices` when it has any. @throws SchemaError */
std::vector<std::string> stringListValue(const ParameterSpec& spec, const Value& value);

/**
 * @brief One parameter of `Owner`: its ParameterSpec and its accessors. Built by
 * numberParameter(), integerParameter(), ... and the chained setters below.
 */
template <class Owner>
class ParameterField
{
 public:
  using Getter = std::function<Value(const Owner&)>;
  /** Stores a value; throws SchemaError (at the value's key) when the type cannot hold it. */
  using Setter = std::function<void(const ParameterSpec&, const Value&, Owner*)>;
  using Condition = std::function<bool(const Owner&)>;

  ParameterField(const std::string& name, ParameterType type, Getter get, Setter set)
      : get_(std::move(get)), set_(std::move(set))
  {
    spec_.name = name;
    spec_.type = type;
  }

  ParameterField& unit(const std::string& unit)
  {
    spec_.unit = unit;
    return *this;
  }
  ParameterField& range(const ParameterRange& range)
  {
    spec_.range = range;
    return *this;
  }
  ParameterField& choices(const std::vector<std::string>& choices)
  {
    spec_.choices = choices;
    return *this;
  }
  ParameterField& note(const std::string& note)
  {
    spec_.note = note;
    return *this;
  }
  /** @brief A further condition, `text` in messages, that `holds` checks. */
  ParameterField& also(const std::string& text, Condition holds)
  {
    spec_.also = text;
    also_ = std::move(holds);
    return *this;
  }
  ParameterField& describe(const std::string& description)
  {
    spec_.description = description;
    return *this;
  }
  ParameterField& reconfigurable(bool reconfigurable = true)
  {
    spec_.reconfigurable = reconfigurable;
    return *this;
  }

  const ParameterSpec& spec() const
  {
    return spec_;
  }
  const std::string& name() const
  {
    return spec_.name;
  }
  Value get(const Owner& owner) const
  {
    return get_(owner);
  }
  /** @throws SchemaError naming `value`'s key when its type, or the C++ type, cannot hold it */
  void set(const Value& value, Owner* owner) const
  {
    set_(spec_, value, owner);
  }

  /** @brief Empty when the value in `owner` meets the spec, else outOfRange(). */
  std::string check(const Owner& owner, const std::string& separator) const
  {
    const bool numeric = spec_.type == ParameterType::kInt || spec_.type == ParameterType::kDouble;
    if (!also_ && !numeric && (spec_.type != ParameterType::kString || spec_.choices.empty()))
      return std::string();  // nothing to check: the type holds only what it may
    const Value value = get_(owner);
    bool ok = !also_ || also_(owner);
    if (numeric)
      ok = ok && spec_.range.contains(value.asAnyNumber());
    else if (spec_.type == ParameterType::kString && !spec_.choices.empty())
      ok = ok && isChoice(value.asString());
    return ok ? std::string() : outOfRange(spec_, value, separator);
  }

  /** @brief The same parameter of a struct that holds an Owner as `member`. */
  template <class Outer>
  ParameterField<Outer> lifted(Owner Outer::*member) const
  {
    const Getter get = get_;
    const Setter set = set_;
    ParameterField<Outer> out(
        spec_.name, spec_.type, [get, member](const Outer& outer) { return get(outer.*member); },
        [set, member](const ParameterSpec& spec, const Value& value, Outer* outer)
        { set(spec, value, &(outer->*member)); });
    out.spec_ = spec_;
    if (also_)
    {
      const Condition holds = also_;
      out.also_ = [holds, member](const Outer& outer) { return holds(outer.*member); };
    }
    return out;
  }

 private:
  template <class Other>
  friend class ParameterField;

  bool isChoice(const std::string& text) const
  {
    for (const std::string& choice : spec_.choices)
      if (choice == text)
        return true;
    return false;
  }

  ParameterSpec spec_;
  Getter get_;
  Setter set_;
  Condition also_;
};

/** @brief A double member. */
template <class Owner>
ParameterField<Owner> numberParameter(const std::string& name, double Owner::*member)
{
  return ParameterField<Owner>(
      name, ParameterType::kDouble, [member](const Owner& o) { return Value::number(o.*member); },
      [member](const ParameterSpec&, const Value& value, Owner* o) { o->*member = value.asNumber(); });
}

/** @brief An integer member of any integer type; a value the type cannot hold is refused with
 *  the requirement. */
template <class Owner, class Integer>
ParameterField<Owner> integerParameter(const std::string& name, Integer Owner::*member)
{
  return ParameterField<Owner>(
      name, ParameterType::kInt,
      [member](const Owner& o) { return Value::integer(static_cast<std::int64_t>(o.*member)); },
      [member](const ParameterSpec& spec, const Value& value, Owner* o)
      {
        const std::int64_t n = integerValue(value);
        const bool negative = n < 0;
        if ((negative && (!std::numeric_limits<Integer>::is_signed ||
                          n < static_cast<std::int64_t>(std::numeric_limits<Integer>::min()))) ||
            (!negative && static_cast<std::uint64_t>(n) > std::numeric_limits<Integer>::max()))
          throw SchemaError(value.key(), "is " + std::to_string(n) + ", must be " + spec.requirement());
        o->*member = static_cast<Integer>(n);
      });
}

/** @brief A bool member. */
template <class Owner>
ParameterField<Owner> boolParameter(const std::string& name, bool Owner::*member)
{
  return ParameterField<Owner>(
      name, ParameterType::kBool, [member](const Owner& o) { return Value::boolean(o.*member); },
      [member](const ParameterSpec&, const Value& value, Owner* o) { o->*member = value.asBool(); });
}

/** @brief A string member; its choices, if any, are checked by validate(). */
template <class Owner>
ParameterField<Owner> stringParameter(const std::string& name, std::string Owner::*member)
{
  return ParameterField<Owner>(
      name, ParameterType::kString, [member](const Owner& o) { return Value::string(o.*member); },
      [member](const ParameterSpec&, const Value& value, Owner* o) { o->*member = value.asString(); });
}

/** @brief A string-list member; its choices, if any, are checked as it is set. */
template <class Owner>
ParameterField<Owner> stringListParameter(const std::string& name, std::vector<std::string> Owner::*member)
{
  return ParameterField<Owner>(
      name, ParameterType::kStringList,
      [member](const Owner& o)
      {
        Value list = Value::list();
        for (const std::string& text : o.*member)
          list.append(Value::string(text));
        return list;
      },
      [member](const ParameterSpec& spec, const Value& value, Owner* o) { o->*member = stringListValue(spec, value); });
}

/** @brief An enum member, as the texts `text(value)` of `values` (its choices). */
template <class Owner, class Enum>
ParameterField<Owner> enumParameter(const std::string& name, Enum Owner::*member, const std::vector<Enum>& values,
                                    std::string (*text)(Enum))
{
  std::vector<std::string> choices;
  for (Enum value : values)
    choices.push_back(text(value));
  ParameterField<Owner> field(
      name, ParameterType::kString, [member, text](const Owner& o) { return Value::string(text(o.*member)); },
      [member, values, text](const ParameterSpec& spec, const Value& value, Owner* o)
      {
        const std::string& given = value.asString();
        for (Enum candidate : values)
        {
          if (text(candidate) == given)
          {
            o->*member = candidate;
            return;
          }
        }
        throw SchemaError(value.key(), "is '" + given + "', must be " + spec.requirement());
      });
  field.choices(choices);
  return field;
}

}  // namespace core
}  // namespace physics_mapper
