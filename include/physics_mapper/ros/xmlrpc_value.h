/**
 * @file xmlrpc_value.h
 * @brief The parameter server's adapter to the core's model schema: an XmlRpc value (as
 * NodeHandle::getParam() returns it) to a core::Value tree.
 */
#pragma once

#include <xmlrpcpp/XmlRpcValue.h>

#include <string>

#include "physics_mapper/core/common/value.h"
#include "physics_mapper/core/model/model_schema.h"

namespace physics_mapper
{
/**
 * @brief The tree of `value`, with `key` (the full parameter name, e.g.
 * `/physics_mapper/object_models`) as the root's key and '/' between map keys, so that schema
 * errors name parameters as `rosparam get` does. Dates and binary data become null values.
 */
core::Value valueFromXmlRpc(const XmlRpc::XmlRpcValue& value, const std::string& key);

/** @brief The ROS layer's mesh loader for the schema: package:// and file:// resources
 *  (loadMeshResource()) split into convex parts. */
core::MeshSource rosMeshSource();

}  // namespace physics_mapper
