/**
 * @file model_schema.h
 * @brief The one parser of the object-model schema (`object_models`, `static_world`) over a
 * neutral Value tree: the node's parameters (XmlRpc), the batch solver's JSON and the tests all
 * go through it, so the rules and the messages are the same everywhere.
 *
 * The schema (config/default.yaml documents each key):
 * - a model: `{mass, friction, color, primitives: [...]}` or a generator
 *   `{mass, friction, color, generator: square_hole_block, outer_size, hole_size, height}` (Fig. 3)
 *   or `{..., generator: v_groove, slope_rad, face_length, width, thickness}` (Fig. 7);
 * - a primitive: `{type: box | sphere | cylinder | capsule, dimensions, position,
 *   orientation [x, y, z, w] | rpy [r, p, y]}` or `{type: mesh, resource, scale, position,
 *   orientation | rpy}` (one convex primitive per part of the mesh, loaded by a MeshSource);
 * - a static object: `{id, model | primitives, pose, friction}`.
 * Unknown keys are rejected (a misspelt key would otherwise be ignored), every value is range
 * checked before it can reach ODE, and every error names the full key of the value.
 */
#pragma once

#include <Eigen/Core>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "physics_mapper/core/common/value.h"
#include "physics_mapper/core/geometry/pose.h"
#include "physics_mapper/core/geometry/primitive.h"
#include "physics_mapper/core/model/object_model.h"
#include "physics_mapper/core/model/static_world.h"

namespace physics_mapper
{
namespace core
{
/** @brief Models by name (the `object_models` map). */
using ModelLibrary = std::map<std::string, ObjectModel>;

/** @brief The name of the ground plane, which no static object may take. */
constexpr char kGroundObjectId[] = "ground";

/**
 * @brief What a MeshSource throws for a mesh it cannot load: `field` is relative to the mesh
 * primitive ("resource", "scale", "parts[2]", ...).
 */
class MeshSourceError : public std::runtime_error
{
 public:
  MeshSourceError(const std::string& field, const std::string& problem)
      : std::runtime_error(field + " " + problem), field_(field), problem_(problem)
  {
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
  std::string field_;
  std::string problem_;
};

/**
 * @brief Loads the convex parts of a mesh resource, scaled and placed by `pose` in the model's
 * frame. The core has no mesh loader of its own: the ROS layer resolves package:// and
 * file:// URIs, the batch solver file:// URIs and paths. @throws MeshSourceError
 */
using MeshSource =
    std::function<std::vector<Primitive>(const std::string& resource, const Eigen::Vector3d& scale, const Pose& pose)>;

/** @brief The object-model schema's parser (see the file comment). Every function throws
 *  SchemaError naming the full key of the first bad value. */
class ModelSchema
{
 public:
  /** @brief `{position [x, y, z], orientation [x, y, z, w] | rpy [r, p, y]}`, all optional. */
  static Pose parsePose(const Value& value);

  /** @brief One non-mesh primitive `{type, dimensions, position, orientation | rpy}`. */
  static Primitive parsePrimitive(const Value& value);

  /** @brief Whether a primitives[] entry is `{type: mesh, ...}`. */
  static bool isMeshPrimitive(const Value& value);

  /** @brief A `{type: mesh, ...}` entry: one convex primitive per part of the mesh. */
  static std::vector<Primitive> parseMeshPrimitive(const Value& value, const MeshSource& meshes);

  /** @brief One model named `name` (an entry of object_models). */
  static ObjectModel parseObjectModel(const std::string& name, const Value& value, const MeshSource& meshes);

  /** @brief The whole object_models map (an empty list is an empty library). */
  static ModelLibrary parseObjectModels(const Value& value, const MeshSource& meshes);

  /**
   * @brief The static_world list: `{id, model | primitives, pose, friction}` each, ids unique
   * and not kGroundObjectId.
   * @param models the parsed object_models, which `model` refers to
   */
  static std::vector<StaticObject> parseStaticWorld(const Value& value, const ModelLibrary& models,
                                                    const MeshSource& meshes);

  /** @brief Throws SchemaError at the member's key for a member of `value` not in `allowed`. */
  static void requireKnownMembers(const Value& value, const std::set<std::string>& allowed);

 private:
  static std::vector<Primitive> parsePrimitives(const Value& value, const MeshSource& meshes);
  static ObjectModel parseGenerator(const std::string& name, const Value& value, ObjectModel model);
};

}  // namespace core
}  // namespace physics_mapper
