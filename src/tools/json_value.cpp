#include "json_value.h"

#include "physics_mapper/core/mesh/mesh_loader.h"

namespace physics_mapper
{
namespace tools
{
namespace
{
using nlohmann::json;

/** Fills `out` (already placed in its parent, so its key is final) from `value`. */
void fill(const json& value, core::Value* out)
{
  const std::string key = out->key();
  const char separator = out->separator();
  if (value.is_boolean())
    *out = core::Value::boolean(value.get<bool>(), key, separator);
  else if (value.is_number_integer())
    *out = core::Value::integer(value.get<std::int64_t>(), key, separator);
  else if (value.is_number())
    *out = core::Value::number(value.get<double>(), key, separator);
  else if (value.is_string())
    *out = core::Value::string(value.get<std::string>(), key, separator);
  else if (value.is_array())
  {
    *out = core::Value::list(key, separator);
    for (const json& element : value)
      fill(element, &out->append(core::Value()));
  }
  else if (value.is_object())
  {
    *out = core::Value::map(key, separator);
    for (auto it = value.begin(); it != value.end(); ++it)
      fill(it.value(), &out->set(it.key(), core::Value()));
  }
  // null (and binary) stay null
}
}  // namespace

core::Value valueFromJson(const json& value, const std::string& key)
{
  core::Value out(key, '.');
  fill(value, &out);
  return out;
}

json valueToJson(const core::Value& value)
{
  switch (value.type())
  {
    case core::Value::Type::kNull:
      return nullptr;
    case core::Value::Type::kBool:
      return value.asBool();
    case core::Value::Type::kInt:
      return value.asInt();
    case core::Value::Type::kDouble:
      return value.asAnyNumber();
    case core::Value::Type::kString:
      return value.asString();
    case core::Value::Type::kList:
    {
      json out = json::array();
      for (const core::Value& element : value.elements())
        out.push_back(valueToJson(element));
      return out;
    }
    case core::Value::Type::kMap:
    {
      json out = json::object();
      for (const auto& member : value.members())
        out[member.first] = valueToJson(member.second);
      return out;
    }
  }
  return nullptr;
}

core::MeshSource fileMeshSource()
{
  return [](const std::string& resource, const Eigen::Vector3d& scale, const core::Pose& pose)
  {
    try
    {
      return mesh::MeshLoader::convexParts(mesh::MeshLoader::loadFile(mesh::MeshLoader::localPath(resource)), scale,
                                           pose, resource);
    }
    catch (const mesh::MeshError& error)
    {
      throw core::MeshSourceError(error.field(), error.problem());
    }
  };
}

}  // namespace tools
}  // namespace physics_mapper
