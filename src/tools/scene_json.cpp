/**
 * @file scene_json.cpp
 * @brief JSON <-> core conversions of the batch solver (see scene_json.h).
 *
 * Models use the format of config/default.yaml's `object_models` (so the evaluation passes
 * them through unchanged): `primitives` as {type, dimensions, position, orientation | rpy} or
 * {type: mesh, resource: file:// URI, scale, position, orientation | rpy}, or
 * a named `shape` (cube/box/sphere/cylinder), or for static objects a `generator`
 * (square_hole_block, Fig. 3; v_groove, Fig. 7).
 */
#include "scene_json.h"

#include "physics_mapper/mesh/mesh_loader.h"

#include <cmath>
#include <sstream>

namespace physics_mapper
{
namespace tools
{
using core::Pose;
using core::Primitive;
using nlohmann::json;

namespace
{
[[noreturn]] void fail(const std::string& where, const std::string& problem)
{
  throw JsonInputError(where + ": " + problem);
}

const json& member(const json& object, const char* key, const std::string& where)
{
  if (!object.is_object() || !object.contains(key))
    fail(where, std::string("missing '") + key + "'");
  return object.at(key);
}

double number(const json& value, const std::string& where)
{
  if (!value.is_number())
    fail(where, "must be a number");
  return value.get<double>();
}

double numberOr(const json& object, const char* key, double fallback, const std::string& where)
{
  return object.contains(key) ? number(object.at(key), where + "." + key) : fallback;
}

bool boolOr(const json& object, const char* key, bool fallback, const std::string& where)
{
  if (!object.contains(key))
    return fallback;
  if (!object.at(key).is_boolean())
    fail(where + "." + key, "must be true or false");
  return object.at(key).get<bool>();
}

std::vector<double> numbers(const json& value, std::size_t min_size, std::size_t max_size, const std::string& where)
{
  if (!value.is_array() || value.size() < min_size || value.size() > max_size)
  {
    std::ostringstream out;
    out << "must be a list of " << min_size;
    if (max_size != min_size)
      out << " to " << max_size;
    out << " numbers";
    fail(where, out.str());
  }
  std::vector<double> out;
  for (std::size_t k = 0; k < value.size(); ++k)
    out.push_back(number(value[k], where + "[" + std::to_string(k) + "]"));
  return out;
}

/** {position, orientation [x, y, z, w] | rpy}; both optional. The core checks the values. */
Pose pose(const json& object, const std::string& where)
{
  Pose out;
  if (!object.is_object())
    fail(where, "must be an object");
  if (object.contains("position"))
  {
    const std::vector<double> p = numbers(object.at("position"), 3, 3, where + ".position");
    out.position = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  if (object.contains("orientation") && object.contains("rpy"))
    fail(where, "give orientation or rpy, not both");
  if (object.contains("orientation"))
  {
    const std::vector<double> q = numbers(object.at("orientation"), 4, 4, where + ".orientation");
    out.orientation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);  // Eigen: (w, x, y, z)
  }
  else if (object.contains("rpy"))
  {
    const std::vector<double> r = numbers(object.at("rpy"), 3, 3, where + ".rpy");
    out.orientation = Pose::fromXyzRpy(0, 0, 0, r[0], r[1], r[2]).orientation;
  }
  return out;
}

Primitive primitive(const json& object, const std::string& where)
{
  const json& type_json = member(object, "type", where);
  Primitive::Type type;
  if (!type_json.is_string() || !Primitive::parseType(type_json.get<std::string>(), &type))
    fail(where + ".type", "must be box, sphere, cylinder or capsule");
  const Pose placement = pose(object, where);
  const std::string dims = where + ".dimensions";
  switch (type)
  {
    case Primitive::Type::kBox:
    {
      const std::vector<double> d = numbers(member(object, "dimensions", where), 3, 3, dims);
      return Primitive::box(d[0], d[1], d[2], placement);
    }
    case Primitive::Type::kSphere:
      return Primitive::sphere(numbers(member(object, "dimensions", where), 1, 1, dims)[0], placement);
    case Primitive::Type::kCylinder:
    {
      const std::vector<double> d = numbers(member(object, "dimensions", where), 2, 2, dims);
      return Primitive::cylinder(d[0], d[1], placement);
    }
    case Primitive::Type::kCapsule:
    {
      const std::vector<double> d = numbers(member(object, "dimensions", where), 2, 2, dims);
      return Primitive::capsule(d[0], d[1], placement);
    }
    case Primitive::Type::kConvex:
      break;  // convex parts come from meshes, not from a type name
  }
  fail(where, "unknown primitive");
}

/** {type: mesh, resource: "file:///abs/path" | "/abs/path", scale, position, orientation | rpy}:
 *  one convex primitive per part (no package:// here: the solver has no ROS). */
std::vector<Primitive> meshPrimitives(const json& object, const std::string& where)
{
  const json& resource = member(object, "resource", where);
  if (!resource.is_string())
    fail(where + ".resource", "must be a string");
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  if (object.contains("scale"))
  {
    const std::vector<double> s = numbers(object.at("scale"), 3, 3, where + ".scale");
    scale = Eigen::Vector3d(s[0], s[1], s[2]);
  }
  try
  {
    const std::string uri = resource.get<std::string>();
    return mesh::MeshLoader::convexParts(mesh::MeshLoader::loadFile(mesh::MeshLoader::localPath(uri)), scale,
                                         pose(object, where), uri);
  }
  catch (const mesh::MeshError& error)
  {
    fail(where + "." + error.field(), error.problem());
  }
}

std::vector<Primitive> primitives(const json& list, const std::string& where)
{
  if (!list.is_array() || list.empty())
    fail(where, "must be a non-empty list");
  std::vector<Primitive> out;
  for (std::size_t k = 0; k < list.size(); ++k)
  {
    const std::string at = where + "[" + std::to_string(k) + "]";
    if (list[k].is_object() && list[k].contains("type") && list[k].at("type") == "mesh")
    {
      const std::vector<Primitive> parts = meshPrimitives(list[k], at);
      out.insert(out.end(), parts.begin(), parts.end());
      continue;
    }
    out.push_back(primitive(list[k], at));
  }
  return out;
}

/** A dynamic object's model: primitives, or a named shape {shape, size | radius, length}. */
core::ObjectModel model(const json& object, const std::string& where)
{
  core::ObjectModel out;
  const double mass = numberOr(object, "mass", 1.0, where);
  if (object.contains("primitives"))
  {
    out.primitives = primitives(object.at("primitives"), where + ".primitives");
    out.mass = mass;
  }
  else if (object.contains("shape"))
  {
    const std::string shape = object.at("shape").is_string() ? object.at("shape").get<std::string>() : "";
    if (shape == "cube")
      out = core::ObjectModel::cube("", number(member(object, "size", where), where + ".size"), mass);
    else if (shape == "box")
    {
      const std::vector<double> d = numbers(member(object, "size", where), 3, 3, where + ".size");
      out = core::ObjectModel::box("", d[0], d[1], d[2], mass);
    }
    else if (shape == "sphere")
      out = core::ObjectModel::sphere("", number(member(object, "radius", where), where + ".radius"), mass);
    else if (shape == "cylinder")
      out = core::ObjectModel::cylinder("", number(member(object, "radius", where), where + ".radius"),
                                        number(member(object, "length", where), where + ".length"), mass);
    else
      fail(where + ".shape", "must be cube, box, sphere or cylinder");
  }
  else
    fail(where, "give 'primitives' or 'shape'");
  out.name = object.contains("name") && object.at("name").is_string() ? object.at("name").get<std::string>() : "";
  out.friction = numberOr(object, "friction", out.friction, where);
  return out;
}

core::StaticObject staticObject(const json& object, const std::string& where)
{
  const json& id = member(object, "id", where);
  if (!id.is_string())
    fail(where + ".id", "must be a string");
  const Pose placement = object.contains("pose") ? pose(object.at("pose"), where + ".pose") : Pose();
  core::StaticObject out;
  if (object.contains("generator"))
  {
    const std::string generator = object.at("generator").is_string() ? object.at("generator").get<std::string>() : "";
    auto value = [&](const char* key) { return number(member(object, key, where), where + "." + key); };
    if (generator == "square_hole_block")
      out = core::StaticObject::squareHoleBlock(id, value("outer_size"), value("hole_size"), value("height"), placement);
    else if (generator == "v_groove")
      out = core::StaticObject::vGroove(id, value("slope_rad"), value("face_length"), value("width"),
                                        value("thickness"), placement);
    else
      fail(where + ".generator", "must be square_hole_block or v_groove");
  }
  else if (object.contains("primitives"))
  {
    out.id = id;
    out.pose = placement;
    out.primitives = primitives(object.at("primitives"), where + ".primitives");
  }
  else
    fail(where, "give 'generator' or 'primitives'");
  out.friction = numberOr(object, "friction", out.friction, where);
  return out;
}

core::StaticWorld staticWorld(const json& object, const std::string& where)
{
  core::StaticWorld out;
  out.ground_plane = boolOr(object, "ground_plane", out.ground_plane, where);
  out.ground_height = numberOr(object, "ground_height_m", out.ground_height, where);
  out.ground_friction = numberOr(object, "ground_friction", out.ground_friction, where);
  if (object.contains("objects"))
  {
    const json& list = object.at("objects");
    if (!list.is_array())
      fail(where + ".objects", "must be a list");
    for (std::size_t k = 0; k < list.size(); ++k)
      out.objects.push_back(staticObject(list[k], where + ".objects[" + std::to_string(k) + "]"));
  }
  return out;
}

core::SceneObject sceneObject(const json& object, const std::string& where)
{
  core::SceneObject out;
  const json& id = member(object, "id", where);
  if (!id.is_string())
    fail(where + ".id", "must be a string");
  out.id = id;
  out.model = model(member(object, "model", where), where + ".model");
  const json& hypotheses = member(object, "hypotheses", where);
  if (!hypotheses.is_array())
    fail(where + ".hypotheses", "must be a list");
  for (std::size_t k = 0; k < hypotheses.size(); ++k)
  {
    const std::string at = where + ".hypotheses[" + std::to_string(k) + "]";
    out.hypotheses.emplace_back(pose(hypotheses[k], at), numberOr(hypotheses[k], "probability", 1.0, at));
  }
  return out;
}

core::PhysicsParameters physics(const json& object, const std::string& where)
{
  core::PhysicsParameters out;
  out.penetration_threshold_m = numberOr(object, "penetration_threshold_m", out.penetration_threshold_m, where);
  out.jitter_threshold = numberOr(object, "jitter_threshold", out.jitter_threshold, where);
  out.settle_time_sec = numberOr(object, "settle_time_sec", out.settle_time_sec, where);
  out.time_step_sec = numberOr(object, "time_step_sec", out.time_step_sec, where);
  out.rest_time_sec = numberOr(object, "rest_time_sec", out.rest_time_sec, where);
  out.gravity = numberOr(object, "gravity", out.gravity, where);
  const double seed = numberOr(object, "seed", static_cast<double>(out.seed), where);
  if (!(seed >= 0.0 && seed <= 4294967295.0) || std::floor(seed) != seed)
    fail(where + ".seed", "must be an integer in [0, 2^32 - 1]");
  out.seed = static_cast<unsigned long>(seed);
  const std::string problem = out.validate();
  if (!problem.empty())
    fail(where, problem);
  return out;
}

/** The refinement's settings: "refine" (bool) and "refine_*" keys beside the search's. */
void refineFromJson(const json& object, const std::string& where, core::RefineParameters* out)
{
  out->enabled = boolOr(object, "refine", out->enabled, where);
  if (object.contains("refine_target") && (!object.at("refine_target").is_string() ||
                                           !core::parseRefineTarget(object.at("refine_target"), &out->target)))
    fail(where + ".refine_target", "must be prior or posterior");
  const double iterations =
      numberOr(object, "refine_max_iterations", static_cast<double>(out->max_iterations), where);
  if (!(iterations >= 0.0 && iterations <= 100000.0) || std::floor(iterations) != iterations)
    fail(where + ".refine_max_iterations", "must be an integer in [0, 100000]");
  out->max_iterations = static_cast<std::size_t>(iterations);
  out->time_limit_sec = numberOr(object, "refine_time_limit_sec", out->time_limit_sec, where);
  out->step_fraction = numberOr(object, "refine_step_fraction", out->step_fraction, where);
  out->max_step_m = numberOr(object, "refine_max_step_m", out->max_step_m, where);
  out->settle_time_sec = numberOr(object, "refine_settle_time_sec", out->settle_time_sec, where);
}

core::SearchParameters search(const json& object, const std::string& where)
{
  core::SearchParameters out;
  out.probability_threshold = numberOr(object, "probability_threshold", out.probability_threshold, where);
  out.time_budget_sec = numberOr(object, "time_budget_sec", out.time_budget_sec, where);
  const double limit = numberOr(object, "max_configurations", static_cast<double>(out.max_configurations), where);
  if (!(limit >= 0.0 && limit <= 1e12) || std::floor(limit) != limit)
    fail(where + ".max_configurations", "must be an integer >= 0");
  out.max_configurations = static_cast<std::size_t>(limit);
  if (object.contains("selection") &&
      (!object.at("selection").is_string() || !core::parseSelection(object.at("selection"), &out.selection)))
    fail(where + ".selection", "must be min_jitter or max_probability");
  if (object.contains("strategy") &&
      (!object.at("strategy").is_string() || !core::parseStrategy(object.at("strategy"), &out.strategy)))
    fail(where + ".strategy", "must be fast or paper");
  out.normalise_probabilities = boolOr(object, "normalise_probabilities", out.normalise_probabilities, where);
  refineFromJson(object, where, &out.refine);
  const std::string problem = out.validate();
  if (!problem.empty())
    fail(where, problem);
  return out;
}

const char* outcomeName(core::Outcome outcome)
{
  switch (outcome)
  {
    case core::Outcome::kValid:
      return "valid";
    case core::Outcome::kCollision:
      return "collision";
    case core::Outcome::kUnstable:
      return "unstable";
    case core::Outcome::kMismatch:
      return "mismatch";
    case core::Outcome::kBounded:
      return "bounded";
  }
  return "unknown";
}

json posesToJson(const std::vector<Pose>& poses)
{
  json out = json::array();
  for (const Pose& p : poses)
    out.push_back(poseToJson(p));
  return out;
}
}  // namespace

Problem problemFromJson(const json& input)
{
  if (!input.is_object())
    fail("problem", "must be a JSON object");
  Problem out;
  if (input.contains("id"))
    out.id = input.at("id").is_string() ? input.at("id").get<std::string>() : input.at("id").dump();
  const json& objects = member(input, "objects", "problem");
  if (!objects.is_array())
    fail("objects", "must be a list");
  for (std::size_t k = 0; k < objects.size(); ++k)
    out.scene.objects.push_back(sceneObject(objects[k], "objects[" + std::to_string(k) + "]"));
  if (input.contains("static_world"))
    out.scene.static_world = staticWorld(input.at("static_world"), "static_world");
  if (input.contains("physics"))
    out.physics = physics(input.at("physics"), "physics");
  if (input.contains("search"))
    out.search = search(input.at("search"), "search");
  out.trace = boolOr(input, "trace", true, "problem");
  return out;
}

json poseToJson(const Pose& p)
{
  const Eigen::Quaterniond& q = p.orientation;
  return json{{"position", {p.position.x(), p.position.y(), p.position.z()}},
              {"orientation", {q.x(), q.y(), q.z(), q.w()}}};
}

json resultToJson(const std::string& id, const core::SearchResult& r, bool trace)
{
  json out{{"id", id},
           {"ok", true},
           {"valid", r.valid},
           {"fallback", r.fallback},
           {"selected", r.selected},
           {"selected_ranks", r.selected_ranks},
           {"probability", r.probability},
           {"jitter", r.jitter},
           {"object_jitter", r.object_jitter},
           {"poses", posesToJson(r.poses)},
           {"settled_poses", posesToJson(r.settled_poses)},
           {"configurations_tested", r.configurations_tested},
           {"configurations_simulated", r.configurations_simulated},
           {"rejected_collision", r.rejected_collision},
           {"rejected_unstable", r.rejected_unstable},
           {"collision_tests", r.collision_tests},
           {"cache_hits", r.cache_hits},
           {"elapsed_sec", r.elapsed_sec},
           {"timed_out", r.timed_out},
           {"node_limit_reached", r.node_limit_reached},
           {"unexplored_probability", r.unexplored_probability},
           {"posterior_probabilities", r.posterior_probabilities},
           {"posterior_means", posesToJson(r.posterior_means)},
           {"valid_probability_mass", r.valid_probability_mass},
           {"tested_probability_mass", r.tested_probability_mass},
           {"total_probability_mass", r.total_probability_mass},
           {"refined_poses", posesToJson(r.refined_poses)},
           {"refined_valid", r.refined_valid},
           {"refine_outcome", r.refine_outcome},
           {"refine_iterations", r.refine_iterations},
           {"refine_elapsed_sec", r.refine_elapsed_sec}};
  if (trace)
  {
    json nodes = json::array();
    for (const core::TraceEntry& e : r.trace)
      nodes.push_back(json{{"ranks", e.ranks},
                           {"probability", e.probability},
                           {"outcome", outcomeName(e.outcome)},
                           {"jitter", e.jitter},
                           {"expanded", e.expanded},
                           {"simulated", e.simulated},
                           {"detail", e.detail}});
    out["trace"] = nodes;
  }
  return out;
}

}  // namespace tools
}  // namespace physics_mapper
