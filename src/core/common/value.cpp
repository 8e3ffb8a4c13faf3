#include "physics_mapper/core/common/value.h"

#include <cmath>

#include "physics_mapper/core/common/format_number.h"
#include "physics_mapper/core/common/schema_error.h"

namespace physics_mapper
{
namespace core
{
Value::Value(const std::string& key, char separator) : key_(key), separator_(separator) {}

Value Value::boolean(bool value, const std::string& key, char separator)
{
  Value out(key, separator);
  out.type_ = Type::kBool;
  out.bool_ = value;
  return out;
}

Value Value::integer(std::int64_t value, const std::string& key, char separator)
{
  Value out(key, separator);
  out.type_ = Type::kInt;
  out.int_ = value;
  return out;
}

Value Value::number(double value, const std::string& key, char separator)
{
  Value out(key, separator);
  out.type_ = Type::kDouble;
  out.double_ = value;
  return out;
}

Value Value::string(const std::string& value, const std::string& key, char separator)
{
  Value out(key, separator);
  out.type_ = Type::kString;
  out.string_ = value;
  return out;
}

Value Value::list(const std::string& key, char separator)
{
  Value out(key, separator);
  out.type_ = Type::kList;
  return out;
}

Value Value::map(const std::string& key, char separator)
{
  Value out(key, separator);
  out.type_ = Type::kMap;
  return out;
}

std::string Value::memberKey(const std::string& name) const
{
  return key_.empty() ? name : key_ + separator_ + name;
}

std::string Value::elementKey(std::size_t index) const
{
  return key_ + "[" + std::to_string(index) + "]";
}

std::string Value::typeName() const
{
  switch (type_)
  {
    case Type::kNull:
      return "nothing";
    case Type::kBool:
      return "a boolean";
    case Type::kInt:
      return "an integer";
    case Type::kDouble:
      return "a number";
    case Type::kString:
      return "a string";
    case Type::kList:
      return "a list";
    case Type::kMap:
      return "a dictionary";
  }
  return "an unsupported value";
}

bool Value::asBool() const
{
  if (type_ != Type::kBool)
  {
    throw SchemaError(key_, "must be true or false, got " + typeName());
  }
  return bool_;
}

std::int64_t Value::asInt() const
{
  if (type_ != Type::kInt)
  {
    throw SchemaError(key_, "must be an integer, got " + typeName());
  }
  return int_;
}

double Value::asAnyNumber() const
{
  if (type_ == Type::kDouble)
  {
    return double_;
  }
  if (type_ == Type::kInt)
  {
    return static_cast<double>(int_);
  }
  throw SchemaError(key_, "must be a number, got " + typeName());
}

double Value::asNumber() const
{
  const double result = asAnyNumber();
  if (!std::isfinite(result))
  {
    throw SchemaError(key_, "must be finite, got " + formatNumber(result));
  }
  return result;
}

const std::string& Value::asString() const
{
  if (type_ != Type::kString)
  {
    throw SchemaError(key_, "must be a string, got " + typeName());
  }
  return string_;
}

const Value::List& Value::elements() const
{
  if (type_ != Type::kList)
  {
    throw SchemaError(key_, "must be a list, got " + typeName());
  }
  return list_;
}

const Value::Map& Value::members() const
{
  if (type_ != Type::kMap)
  {
    throw SchemaError(key_, "must be a dictionary, got " + typeName());
  }
  return map_;
}

bool Value::has(const std::string& name) const
{
  return type_ == Type::kMap && map_.count(name) != 0;
}

const Value& Value::operator[](const std::string& name) const
{
  if (type_ == Type::kMap)
  {
    const auto found = map_.find(name);
    if (found != map_.end())
    {
      return found->second;
    }
  }
  throw SchemaError(memberKey(name), "is required");
}

std::size_t Value::size() const
{
  return type_ == Type::kList ? list_.size() : type_ == Type::kMap ? map_.size() : 0;
}

Value& Value::append(Value element)
{
  if (type_ == Type::kNull)
  {
    type_ = Type::kList;
  }
  if (type_ != Type::kList)
  {
    throw SchemaError(key_, "cannot append to " + typeName());
  }
  element.separator_ = separator_;
  element.rekey(elementKey(list_.size()));
  list_.push_back(std::move(element));
  return list_.back();
}

Value& Value::set(const std::string& name, Value member)
{
  if (type_ == Type::kNull)
  {
    type_ = Type::kMap;
  }
  if (type_ != Type::kMap)
  {
    throw SchemaError(key_, "cannot set a member of " + typeName());
  }
  member.separator_ = separator_;
  member.rekey(memberKey(name));
  Value& slot = map_[name];
  slot = std::move(member);
  return slot;
}

void Value::rekey(const std::string& key)
{
  key_ = key;
  for (std::size_t k = 0; k < list_.size(); ++k)
  {
    list_[k].separator_ = separator_;
    list_[k].rekey(elementKey(k));
  }
  for (auto& member : map_)
  {
    member.second.separator_ = separator_;
    member.second.rekey(memberKey(member.first));
  }
}

bool Value::operator==(const Value& other) const
{
  if (type_ != other.type_)
  {
    return false;
  }
  switch (type_)
  {
    case Type::kNull:
      return true;
    case Type::kBool:
      return bool_ == other.bool_;
    case Type::kInt:
      return int_ == other.int_;
    case Type::kDouble:
      return double_ == other.double_;
    case Type::kString:
      return string_ == other.string_;
    case Type::kList:
      return list_ == other.list_;
    case Type::kMap:
      return map_ == other.map_;
  }
  return false;
}

}  // namespace core
}  // namespace physics_mapper
