/**
 * @file value.h
 * @brief A neutral value tree (null, bool, integer, number, string, list, map) with the key path
 * of every node, so that one schema parser serves the parameter server (XmlRpc), JSON and tests.
 */
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace physics_mapper
{
namespace core
{
/**
 * @brief One node of a configuration tree. Each node knows its full key (e.g.
 * `/mapper/object_models/cube/primitives[0]` from the parameter server, with '/' between map
 * keys, or `objects[1].model` from JSON, with '.'), so that a schema error names the value.
 *
 * The typed accessors (asNumber(), asString(), ...) throw SchemaError naming the key and the
 * type found ("must be a number, got a string"); integers are numbers too.
 */
class Value
{
 public:
  enum class Type
  {
    kNull,
    kBool,
    kInt,
    kDouble,
    kString,
    kList,
    kMap
  };
  using List = std::vector<Value>;
  using Map = std::map<std::string, Value>;

  /** @brief A null value with key `key`; map keys of its children are joined with `separator`. */
  explicit Value(const std::string& key = "", char separator = '/');

  static Value boolean(bool value, const std::string& key = "", char separator = '/');
  static Value integer(std::int64_t value, const std::string& key = "", char separator = '/');
  static Value number(double value, const std::string& key = "", char separator = '/');
  static Value string(const std::string& value, const std::string& key = "", char separator = '/');
  /** @brief An empty list; elements are added with append(). */
  static Value list(const std::string& key = "", char separator = '/');
  /** @brief An empty map; members are added with set(). */
  static Value map(const std::string& key = "", char separator = '/');

  Type type() const
  {
    return type_;
  }
  bool isNull() const
  {
    return type_ == Type::kNull;
  }
  bool isNumber() const
  {
    return type_ == Type::kInt || type_ == Type::kDouble;
  }
  bool isList() const
  {
    return type_ == Type::kList;
  }
  bool isMap() const
  {
    return type_ == Type::kMap;
  }
  bool isString() const
  {
    return type_ == Type::kString;
  }

  /** @brief The full key path of this node. */
  const std::string& key() const
  {
    return key_;
  }
  char separator() const
  {
    return separator_;
  }
  /** @brief Key of member `name` of this node (whether present or not): `key/name` or `key.name`. */
  std::string memberKey(const std::string& name) const;
  /** @brief Key of element `index` of this node: `key[index]`. */
  std::string elementKey(std::size_t index) const;

  /** @brief "a number", "a list", ... as used in error messages. */
  std::string typeName() const;

  /** @throws SchemaError unless a boolean ("must be true or false") */
  bool asBool() const;
  /** @throws SchemaError unless an integer */
  std::int64_t asInt() const;
  /** @brief An integer or a number. @throws SchemaError otherwise, or when not finite */
  double asNumber() const;
  /** @brief Like asNumber(), but infinities and NaN are returned too (for serialised results). */
  double asAnyNumber() const;
  /** @throws SchemaError unless a string */
  const std::string& asString() const;
  /** @brief The elements of a list. @throws SchemaError unless a list */
  const List& elements() const;
  /** @brief The members of a map, sorted by key. @throws SchemaError unless a map */
  const Map& members() const;

  /** @brief Whether this is a map with member `name`. */
  bool has(const std::string& name) const;
  /** @brief Member `name` of a map. @throws SchemaError (at the member's key) when absent */
  const Value& operator[](const std::string& name) const;
  /** @brief Number of elements of a list or members of a map, else 0. */
  std::size_t size() const;

  /** @brief Adds an element to a list; its key is set to elementKey(). @return the element */
  Value& append(Value element);
  /** @brief Sets member `name` of a map (a null value becomes a map); its key is set to
   *  memberKey(name). @return the member */
  Value& set(const std::string& name, Value member);

  /** @brief Same type and contents (keys are not compared). */
  bool operator==(const Value& other) const;
  bool operator!=(const Value& other) const
  {
    return !(*this == other);
  }

 private:
  /** @brief Gives this node and its descendants the key `key`. */
  void rekey(const std::string& key);

  Type type_ = Type::kNull;
  std::string key_;
  char separator_ = '/';
  bool bool_ = false;
  std::int64_t int_ = 0;
  double double_ = 0.0;
  std::string string_;
  List list_;
  Map map_;
};

}  // namespace core
}  // namespace physics_mapper
