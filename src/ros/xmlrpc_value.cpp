#include "physics_mapper/ros/xmlrpc_value.h"

#include "physics_mapper/core/mesh/mesh_loader.h"
#include "physics_mapper/ros/mesh_conversions.h"

namespace physics_mapper
{
namespace
{
using XmlRpc::XmlRpcValue;

/** Fills `out` (already placed in its parent, so its key is final) from `value`. */
void fill(const XmlRpcValue& value, core::Value* out)
{
  switch (value.getType())
  {
    case XmlRpcValue::TypeBoolean:
      *out = core::Value::boolean(static_cast<bool>(value), out->key(), out->separator());
      break;
    case XmlRpcValue::TypeInt:
      *out = core::Value::integer(static_cast<int>(value), out->key(), out->separator());
      break;
    case XmlRpcValue::TypeDouble:
      *out = core::Value::number(static_cast<double>(value), out->key(), out->separator());
      break;
    case XmlRpcValue::TypeString:
      *out = core::Value::string(static_cast<std::string>(value), out->key(), out->separator());
      break;
    case XmlRpcValue::TypeArray:
      *out = core::Value::list(out->key(), out->separator());
      for (int k = 0; k < value.size(); ++k)
      {
        fill(value[k], &out->append(core::Value()));
      }
      break;
    case XmlRpcValue::TypeStruct:
      *out = core::Value::map(out->key(), out->separator());
      for (auto it = value.begin(); it != value.end(); ++it)
      {
        fill(it->second, &out->set(it->first, core::Value()));
      }
      break;
    default:
      break;  // TypeInvalid, TypeDateTime, TypeBase64: null
  }
}
}  // namespace

core::Value valueFromXmlRpc(const XmlRpcValue& value, const std::string& key)
{
  core::Value out(key, '/');
  fill(value, &out);
  return out;
}

core::MeshSource rosMeshSource()
{
  return [](const std::string& resource, const Eigen::Vector3d& scale, const core::Pose& pose)
  {
    try
    {
      return mesh::MeshLoader::convexParts(loadMeshResource(resource), scale, pose, resource);
    }
    catch (const mesh::MeshError& error)
    {
      throw core::MeshSourceError(error.field(), error.problem());
    }
  };
}

}  // namespace physics_mapper
