/**
 * @file json_value.h
 * @brief The tools' adapter to the core's Value tree: nlohmann JSON <-> core::Value, so that
 * the batch solver parses models with the core's one schema (core::ModelSchema) and writes
 * results with its one serialiser (core::SearchResultSerialiser).
 *
 * Private to src/tools/: links only the core libraries and the header-only nlohmann JSON.
 */
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "physics_mapper/core/common/value.h"
#include "physics_mapper/core/model/model_schema.h"

namespace physics_mapper
{
namespace tools
{
/**
 * @brief The tree of `json` with `key` (e.g. "objects[1].model") as the root's key and '.'
 * between map keys, as the solver's error messages name fields.
 */
core::Value valueFromJson(const nlohmann::json& json, const std::string& key);

/** @brief JSON of a tree (non-finite numbers become null, as nlohmann writes them). */
nlohmann::json valueToJson(const core::Value& value);

/** @brief The solver's mesh loader for the schema: file:// URIs and absolute paths (no
 *  package://: the tools have no ROS), split into convex parts. */
core::MeshSource fileMeshSource();

}  // namespace tools
}  // namespace physics_mapper
