#include "physics_mapper/ros/parameters.h"

#include <ros/console.h>
#include <ros/names.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "physics_mapper/core/input_check.h"
#include "physics_mapper/core/input_error.h"
#include "physics_mapper/ros/conversions.h"
#include "physics_mapper/ros/mesh_conversions.h"

namespace physics_mapper
{
namespace
{
using core::InputCheck;
using XmlRpc::XmlRpcValue;

std::string typeName(const XmlRpcValue& value)
{
  switch (value.getType())
  {
    case XmlRpcValue::TypeBoolean:
      return "a boolean";
    case XmlRpcValue::TypeInt:
      return "an integer";
    case XmlRpcValue::TypeDouble:
      return "a number";
    case XmlRpcValue::TypeString:
      return "a string";
    case XmlRpcValue::TypeArray:
      return "a list";
    case XmlRpcValue::TypeStruct:
      return "a dictionary";
    default:
      return "an unsupported value";
  }
}

double toNumber(const XmlRpcValue& value, const std::string& key)
{
  double result = 0.0;
  if (value.getType() == XmlRpcValue::TypeDouble)
  {
    result = static_cast<double>(value);
  }
  else if (value.getType() == XmlRpcValue::TypeInt)
  {
    result = static_cast<int>(value);
  }
  else
  {
    throw ParameterError(key, "must be a number, got " + typeName(value));
  }
  if (!std::isfinite(result))
  {
    throw ParameterError(key, "must be finite, got " + formatNumber(result));
  }
  return result;
}

int toInt(const XmlRpcValue& value, const std::string& key)
{
  if (value.getType() != XmlRpcValue::TypeInt)
  {
    throw ParameterError(key, "must be an integer, got " + typeName(value));
  }
  return static_cast<int>(value);
}

bool toBool(const XmlRpcValue& value, const std::string& key)
{
  if (value.getType() != XmlRpcValue::TypeBoolean)
  {
    throw ParameterError(key, "must be true or false, got " + typeName(value));
  }
  return static_cast<bool>(value);
}

std::string toString(const XmlRpcValue& value, const std::string& key)
{
  if (value.getType() != XmlRpcValue::TypeString)
  {
    throw ParameterError(key, "must be a string, got " + typeName(value));
  }
  return static_cast<std::string>(value);
}

/** @param count the required length, or -1 for any */
std::vector<double> toNumbers(const XmlRpcValue& value, const std::string& key, int count)
{
  if (value.getType() != XmlRpcValue::TypeArray)
  {
    throw ParameterError(key, "must be a list of numbers, got " + typeName(value));
  }
  if (count >= 0 && value.size() != count)
  {
    throw ParameterError(key, "must have " + std::to_string(count) + " numbers, got " + std::to_string(value.size()));
  }
  std::vector<double> numbers;
  for (int k = 0; k < value.size(); ++k)
  {
    numbers.push_back(toNumber(value[k], key + "[" + std::to_string(k) + "]"));
  }
  return numbers;
}

void requireStruct(const XmlRpcValue& value, const std::string& key)
{
  if (value.getType() != XmlRpcValue::TypeStruct)
  {
    throw ParameterError(key, "must be a dictionary, got " + typeName(value));
  }
}

/** @brief Rejects misspelt keys, which would otherwise be ignored silently. */
void requireKnownMembers(const XmlRpcValue& value, const std::string& key, const std::set<std::string>& allowed)
{
  for (auto it = value.begin(); it != value.end(); ++it)
  {
    if (allowed.count(it->first) == 0)
    {
      std::string list;
      for (const std::string& name : allowed)
      {
        list += (list.empty() ? "" : ", ") + name;
      }
      throw ParameterError(key + "/" + it->first, "unknown key (allowed: " + list + ")");
    }
  }
}

double requiredNumber(const XmlRpcValue& value, const std::string& member, const std::string& key)
{
  if (!value.hasMember(member))
  {
    throw ParameterError(key + "/" + member, "is required");
  }
  return toNumber(value[member], key + "/" + member);
}

void checkRange(double value, double min, double max, const std::string& key, const std::string& unit = "")
{
  if (!(value >= min && value <= max))
  {
    throw ParameterError(key, "is " + formatNumber(value) + unit + ", must be in [" + formatNumber(min) + ", " + formatNumber(max) + "]");
  }
}

void checkPositive(double value, double max, const std::string& key, const std::string& unit = "")
{
  if (!(value > 0.0 && value <= max))
  {
    throw ParameterError(key, "is " + formatNumber(value) + unit + ", must be in (0, " + formatNumber(max) + "]");
  }
}

void checkSize(double value, const std::string& key)
{
  checkRange(value, InputCheck::kMinSize, InputCheck::kMaxSize, key, " m");
}

/** @brief The core's own model check as a last line of defence, reported with the key. */
core::ObjectModel checked(const core::ObjectModel& model, const std::string& key)
{
  try
  {
    core::InputCheck::checkModel(model, model.name);
  }
  catch (const core::InputError& error)
  {
    throw ParameterError(key, error.what());
  }
  return model;
}

core::ObjectModel parseGenerator(const std::string& name, const XmlRpcValue& value, const std::string& key,
                                 core::ObjectModel model)
{
  const std::string generator = toString(value["generator"], key + "/generator");
  if (generator == "square_hole_block")
  {
    requireKnownMembers(value, key, {"mass", "friction", "color", "generator", "outer_size", "hole_size", "height"});
    const double outer = requiredNumber(value, "outer_size", key);
    const double hole = requiredNumber(value, "hole_size", key);
    const double height = requiredNumber(value, "height", key);
    checkSize(outer, key + "/outer_size");
    checkSize(hole, key + "/hole_size");
    checkSize(height, key + "/height");
    if (hole + 2.0 * InputCheck::kMinSize > outer)
    {
      throw ParameterError(key + "/hole_size",
                           "is " + formatNumber(hole) + " m, must be smaller than outer_size " + formatNumber(outer) + " m");
    }
    model.primitives = core::StaticObject::squareHoleBlock(name, outer, hole, height).primitives;
  }
  else if (generator == "v_groove")
  {
    requireKnownMembers(value, key,
                        {"mass", "friction", "color", "generator", "slope_rad", "face_length", "width", "thickness"});
    const double slope = requiredNumber(value, "slope_rad", key);
    const double face_length = requiredNumber(value, "face_length", key);
    const double width = requiredNumber(value, "width", key);
    const double thickness = requiredNumber(value, "thickness", key);
    if (!(slope > 0.0 && slope < M_PI / 2.0))
    {
      throw ParameterError(key + "/slope_rad", "is " + formatNumber(slope) + " rad, must be in (0, pi/2)");
    }
    checkSize(face_length, key + "/face_length");
    checkSize(width, key + "/width");
    checkSize(thickness, key + "/thickness");
    model.primitives = core::StaticObject::vGroove(name, slope, face_length, width, thickness).primitives;
  }
  else
  {
    throw ParameterError(key + "/generator",
                         "unknown generator '" + generator + "' (known: square_hole_block, v_groove)");
  }
  return model;
}

/** @brief Levenshtein distance, for "did you mean" suggestions of misspelt keys. */
std::size_t editDistance(const std::string& a, const std::string& b)
{
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
  {
    row[j] = j;
  }
  for (std::size_t i = 1; i <= a.size(); ++i)
  {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
    {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}
}  // namespace

const std::set<std::string>& acceptedForeignParameterKeys()
{
  static const std::set<std::string> keys{"diagnostic_period", "ground_truth"};
  return keys;
}

std::vector<std::string> unknownParameterKeys(const ros::NodeHandle& private_nh, const std::set<std::string>& known)
{
  constexpr std::size_t kMaxSuggestionEdits = 3;
  std::vector<std::string> unknown;
  XmlRpcValue all;
  if (!private_nh.getParam(private_nh.getNamespace(), all) || all.getType() != XmlRpcValue::TypeStruct)
  {
    return unknown;  // nothing set, or the namespace holds a single value
  }
  for (auto it = all.begin(); it != all.end(); ++it)
  {
    const std::string& key = it->first;
    if (known.count(key) != 0 || acceptedForeignParameterKeys().count(key) != 0)
    {
      continue;
    }
    std::string entry = private_nh.getNamespace() + "/" + key;
    std::size_t best = kMaxSuggestionEdits + 1;
    std::string suggestion;
    for (const std::string& candidate : known)
    {
      const std::size_t distance = editDistance(key, candidate);
      if (distance < best)
      {
        best = distance;
        suggestion = candidate;
      }
    }
    if (!suggestion.empty())
    {
      entry += " (did you mean " + suggestion + "?)";
    }
    unknown.push_back(entry);
  }
  std::sort(unknown.begin(), unknown.end());
  return unknown;
}

core::Pose parsePose(const XmlRpcValue& value, const std::string& key)
{
  core::Pose pose;
  if (value.hasMember("position"))
  {
    const std::vector<double> p = toNumbers(value["position"], key + "/position", 3);
    for (int k = 0; k < 3; ++k)
    {
      checkRange(p[k], -InputCheck::kMaxCoordinate, InputCheck::kMaxCoordinate,
                 key + "/position[" + std::to_string(k) + "]", " m");
    }
    pose.position = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  const bool has_quaternion = value.hasMember("orientation");
  const bool has_rpy = value.hasMember("rpy");
  if (has_quaternion && has_rpy)
  {
    throw ParameterError(key, "give either orientation [x, y, z, w] or rpy [r, p, y], not both");
  }
  if (has_quaternion)
  {
    const std::vector<double> q = toNumbers(value["orientation"], key + "/orientation", 4);
    const double squared_norm = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (std::abs(squared_norm - 1.0) > 0.01)
    {
      throw ParameterError(key + "/orientation",
                           "quaternion [x, y, z, w] has squared norm " + formatNumber(squared_norm) + ", must be 1 +- 0.01");
    }
    pose.orientation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
  }
  if (has_rpy)
  {
    const std::vector<double> rpy = toNumbers(value["rpy"], key + "/rpy", 3);
    pose.orientation = core::Pose::fromXyzRpy(0, 0, 0, rpy[0], rpy[1], rpy[2]).orientation;
  }
  return pose;
}

/** @brief Whether a primitives[] entry is `{type: mesh, ...}`. */
bool isMeshPrimitive(const XmlRpcValue& value)
{
  return value.getType() == XmlRpcValue::TypeStruct && value.hasMember("type") &&
         value["type"].getType() == XmlRpcValue::TypeString && static_cast<std::string>(value["type"]) == "mesh";
}

/**
 * @brief `{type: mesh, resource: "package://..." | "file:///...", scale: [sx, sy, sz], position,
 * orientation | rpy}`: one convex primitive per part of the mesh.
 */
std::vector<core::Primitive> parseMeshPrimitive(const XmlRpcValue& value, const std::string& key)
{
  requireKnownMembers(value, key, {"type", "resource", "scale", "position", "orientation", "rpy"});
  if (!value.hasMember("resource"))
  {
    throw ParameterError(key + "/resource", "is required (package://<package>/<path> or file:///<absolute path>)");
  }
  const std::string resource = toString(value["resource"], key + "/resource");
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  if (value.hasMember("scale"))
  {
    const std::vector<double> s = toNumbers(value["scale"], key + "/scale", 3);
    for (int k = 0; k < 3; ++k)
    {
      if (!(s[k] > 0.0))
      {
        throw ParameterError(key + "/scale[" + std::to_string(k) + "]", "is " + formatNumber(s[k]) + ", must be > 0");
      }
    }
    scale = Eigen::Vector3d(s[0], s[1], s[2]);
  }
  const core::Pose pose = parsePose(value, key);
  try
  {
    return mesh::MeshLoader::convexParts(loadMeshResource(resource), scale, pose, resource);
  }
  catch (const mesh::MeshError& error)
  {
    throw ParameterError(key + "/" + error.field(), error.problem());
  }
}

core::Primitive parsePrimitive(const XmlRpcValue& value, const std::string& key)
{
  requireStruct(value, key);
  requireKnownMembers(value, key, {"type", "dimensions", "position", "orientation", "rpy"});
  if (!value.hasMember("type"))
  {
    throw ParameterError(key + "/type", "is required (box, sphere, cylinder, capsule or mesh)");
  }
  const std::string type_name = toString(value["type"], key + "/type");
  core::Primitive::Type type;
  if (!core::Primitive::parseType(type_name, &type))
  {
    throw ParameterError(key + "/type", "unknown type '" + type_name + "' (box, sphere, cylinder, capsule or mesh)");
  }
  if (!value.hasMember("dimensions"))
  {
    throw ParameterError(key + "/dimensions", "is required");
  }
  const std::string dimensions_key = key + "/dimensions";
  const core::Pose pose = parsePose(value, key);
  switch (type)
  {
    case core::Primitive::Type::kBox:
    {
      const std::vector<double> d = toNumbers(value["dimensions"], dimensions_key + " (box [x, y, z])", 3);
      for (int k = 0; k < 3; ++k)
      {
        checkSize(d[k], dimensions_key + "[" + std::to_string(k) + "]");
      }
      return core::Primitive::box(d[0], d[1], d[2], pose);
    }
    case core::Primitive::Type::kSphere:
    {
      const std::vector<double> d = toNumbers(value["dimensions"], dimensions_key + " (sphere [radius])", 1);
      checkSize(d[0], dimensions_key + "[0]");
      return core::Primitive::sphere(d[0], pose);
    }
    case core::Primitive::Type::kCylinder:
    case core::Primitive::Type::kCapsule:
    {
      const std::vector<double> d = toNumbers(value["dimensions"], dimensions_key + " ([radius, length])", 2);
      checkSize(d[0], dimensions_key + "[0]");
      checkSize(d[1], dimensions_key + "[1]");
      return type == core::Primitive::Type::kCylinder ? core::Primitive::cylinder(d[0], d[1], pose)
                                                      : core::Primitive::capsule(d[0], d[1], pose);
    }
    case core::Primitive::Type::kConvex:
      break;  // meshes are parsed by parseMeshPrimitive
  }
  throw ParameterError(key + "/type", "unhandled type");
}

core::ObjectModel parseObjectModel(const std::string& name, const XmlRpcValue& value, const std::string& key)
{
  requireStruct(value, key);
  core::ObjectModel model;
  model.name = name;
  if (value.hasMember("mass"))
  {
    model.mass = toNumber(value["mass"], key + "/mass");
    checkPositive(model.mass, InputCheck::kMaxMass, key + "/mass", " kg");
  }
  if (value.hasMember("friction"))
  {
    model.friction = toNumber(value["friction"], key + "/friction");
    checkRange(model.friction, 0.0, InputCheck::kMaxFriction, key + "/friction");
  }
  if (value.hasMember("color"))
  {
    const std::vector<double> color = toNumbers(value["color"], key + "/color", -1);
    if (color.size() != 3 && color.size() != 4)
    {
      throw ParameterError(key + "/color",
                           "must be [r, g, b] or [r, g, b, a], got " + std::to_string(color.size()) + " numbers");
    }
    for (std::size_t k = 0; k < color.size(); ++k)
    {
      checkRange(color[k], 0.0, 1.0, key + "/color[" + std::to_string(k) + "]");
      model.color[k] = static_cast<float>(color[k]);
    }
    if (color.size() == 3)
    {
      model.color[3] = 1.0F;
    }
  }
  const bool has_primitives = value.hasMember("primitives");
  const bool has_generator = value.hasMember("generator");
  if (has_primitives == has_generator)
  {
    throw ParameterError(key, "needs exactly one of 'primitives' (a list) and 'generator'");
  }
  if (has_generator)
  {
    return checked(parseGenerator(name, value, key, model), key);
  }
  requireKnownMembers(value, key, {"mass", "friction", "color", "primitives"});

  const XmlRpcValue& primitives = value["primitives"];
  if (primitives.getType() != XmlRpcValue::TypeArray || primitives.size() == 0)
  {
    throw ParameterError(key + "/primitives", "must be a non-empty list, got " + typeName(primitives));
  }
  if (primitives.size() > InputCheck::kMaxPrimitivesPerObject)
  {
    throw ParameterError(key + "/primitives", "has " + std::to_string(primitives.size()) + " entries, at most " +
                                                  std::to_string(InputCheck::kMaxPrimitivesPerObject) + " allowed");
  }
  for (int k = 0; k < primitives.size(); ++k)
  {
    const std::string primitive_key = key + "/primitives[" + std::to_string(k) + "]";
    if (isMeshPrimitive(primitives[k]))
    {
      const std::vector<core::Primitive> parts = parseMeshPrimitive(primitives[k], primitive_key);
      model.primitives.insert(model.primitives.end(), parts.begin(), parts.end());
      continue;
    }
    model.primitives.push_back(parsePrimitive(primitives[k], primitive_key));
  }
  return checked(model, key);
}

ModelLibrary parseObjectModels(const XmlRpcValue& value, const std::string& key)
{
  ModelLibrary models;
  if (value.getType() == XmlRpcValue::TypeArray && value.size() == 0)
  {
    return models;  // `object_models: []` is an empty library
  }
  requireStruct(value, key);
  for (auto it = value.begin(); it != value.end(); ++it)
  {
    models[it->first] = parseObjectModel(it->first, it->second, key + "/" + it->first);
  }
  return models;
}

std::vector<core::StaticObject> parseStaticWorld(const XmlRpcValue& value, const std::string& key,
                                                 const ModelLibrary& models)
{
  std::vector<core::StaticObject> objects;
  if (value.getType() != XmlRpcValue::TypeArray)
  {
    throw ParameterError(key, "must be a list of {id, model | primitives, pose}, got " + typeName(value));
  }
  std::set<std::string> ids;
  for (int k = 0; k < value.size(); ++k)
  {
    const std::string entry_key = key + "[" + std::to_string(k) + "]";
    const XmlRpcValue& entry = value[k];
    requireStruct(entry, entry_key);
    requireKnownMembers(entry, entry_key, {"id", "model", "primitives", "pose", "friction"});
    core::StaticObject object;
    if (!entry.hasMember("id"))
    {
      throw ParameterError(entry_key + "/id", "is required");
    }
    object.id = toString(entry["id"], entry_key + "/id");
    if (object.id.empty())
    {
      throw ParameterError(entry_key + "/id", "must not be empty");
    }
    if (object.id == kGroundId)
    {
      throw ParameterError(entry_key + "/id", "'ground' is reserved for the ground plane (see ground_plane)");
    }
    if (!ids.insert(object.id).second)
    {
      throw ParameterError(entry_key + "/id", "duplicate id '" + object.id + "'");
    }
    const bool has_model = entry.hasMember("model");
    if (has_model == entry.hasMember("primitives"))
    {
      throw ParameterError(entry_key, "needs exactly one of 'model' and 'primitives'");
    }
    if (has_model)
    {
      const std::string model_name = toString(entry["model"], entry_key + "/model");
      const auto found = models.find(model_name);
      if (found == models.end())
      {
        throw ParameterError(entry_key + "/model", "unknown model '" + model_name + "' (not in object_models)");
      }
      object.primitives = found->second.primitives;
      object.friction = found->second.friction;
    }
    else
    {
      core::ObjectModel inline_model;
      XmlRpcValue wrapper;
      wrapper["primitives"] = entry["primitives"];
      inline_model = parseObjectModel(object.id, wrapper, entry_key);
      object.primitives = inline_model.primitives;
    }
    if (entry.hasMember("friction"))
    {
      object.friction = toNumber(entry["friction"], entry_key + "/friction");
      checkRange(object.friction, 0.0, InputCheck::kMaxFriction, entry_key + "/friction");
    }
    if (entry.hasMember("pose"))
    {
      requireStruct(entry["pose"], entry_key + "/pose");
      requireKnownMembers(entry["pose"], entry_key + "/pose", {"position", "orientation", "rpy"});
      object.pose = parsePose(entry["pose"], entry_key + "/pose");
    }
    objects.push_back(object);
  }
  return objects;
}

std::string NodeParameters::validate(const std::string& ns) const
{
  std::ostringstream error;
  if (world_frame.empty() || world_frame[0] == '/')
  {
    error << ns << "world_frame is '" << world_frame << "': must be a non-empty frame id without a leading '/'";
  }
  else if (!(max_rate_hz > 0.0 && std::isfinite(max_rate_hz)))
  {
    error << ns << "max_rate_hz is " << max_rate_hz << ": must be > 0";
  }
  else if (!(max_hypothesis_age_sec >= 0.0 && std::isfinite(max_hypothesis_age_sec)))
  {
    error << ns << "max_hypothesis_age_sec is " << max_hypothesis_age_sec << ": must be >= 0 (0 keeps all)";
  }
  else if (!(transform_timeout_sec >= 0.0 && transform_timeout_sec <= 60.0))
  {
    error << ns << "transform_timeout_sec is " << transform_timeout_sec << ": must be in [0, 60]";
  }
  else if (!(std::abs(ground_height_m) <= InputCheck::kMaxCoordinate))
  {
    error << ns << "ground_height_m is " << ground_height_m << ": |value| must be <= " << InputCheck::kMaxCoordinate;
  }
  else if (!(expected_input_rate_hz >= 0.0 && expected_input_rate_hz <= kMaxExpectedInputRateHz))
  {
    error << ns << "expected_input_rate_hz is " << expected_input_rate_hz << ": must be in [0, "
          << kMaxExpectedInputRateHz << "] (0: no rate check)";
  }
  else if (sync != "latest" && sync != "stamp")
  {
    error << ns << "sync is '" << sync << "': must be latest or stamp";
  }
  else if (!(sync_slop_sec >= 0.0 && sync_slop_sec <= 10.0))
  {
    error << ns << "sync_slop_sec is " << sync_slop_sec << ": must be in [0, 10] s";
  }
  else if (!(prefer_previous_distance_m >= 0.0 && prefer_previous_distance_m <= 10.0))
  {
    error << ns << "prefer_previous_distance_m is " << prefer_previous_distance_m << ": must be in [0, 10] m";
  }
  else if (!(prefer_previous_jitter_margin_m >= 0.0 && std::isfinite(prefer_previous_jitter_margin_m)))
  {
    error << ns << "prefer_previous_jitter_margin_m is " << prefer_previous_jitter_margin_m << ": must be >= 0 m";
  }
  else if (!(prefer_previous_probability_ratio >= 0.0 && prefer_previous_probability_ratio <= 1.0))
  {
    error << ns << "prefer_previous_probability_ratio is " << prefer_previous_probability_ratio
          << ": must be in [0, 1]";
  }
  else if (!(tf_rate_hz >= 0.0 && tf_rate_hz <= 1000.0))
  {
    error << ns << "tf_rate_hz is " << tf_rate_hz << ": must be in [0, 1000] Hz (0: once per search)";
  }
  else if (!(max_stamp_lead_sec >= 0.0 && max_stamp_lead_sec <= kMaxStampLeadSec))
  {
    error << ns << "max_stamp_lead_sec is " << max_stamp_lead_sec << ": must be in [0, " << kMaxStampLeadSec << "]";
  }
  else if (!(forget_frames_after_sec >= kMinForgetFramesAfterSec && forget_frames_after_sec <= 1e9))
  {
    error << ns << "forget_frames_after_sec is " << forget_frames_after_sec << ": must be in ["
          << kMinForgetFramesAfterSec << ", 1e9]";
  }
  else if (!(object_queue_size >= 1 && object_queue_size <= kMaxObjectQueueSize))
  {
    error << ns << "object_queue_size is " << object_queue_size << ": must be in [1, " << kMaxObjectQueueSize << "]";
  }
  if (!error.str().empty())
  {
    return error.str();
  }
  std::set<std::string> topics;
  for (std::size_t k = 0; k < object_topics.size(); ++k)
  {
    const std::string& topic = object_topics[k];
    const std::string key = ns + "object_topics[" + std::to_string(k) + "] is '" + topic + "': ";
    if (topic.empty() || !topics.insert(topic).second)
    {
      return key + "topics must be non-empty and distinct";
    }
    // What NodeHandle::subscribe() would otherwise throw (ros::InvalidNameException) when the
    // node starts; the topics are resolved in the node's namespace, where '~' is not allowed.
    std::string invalid;
    if (!ros::names::validate(topic, invalid))
    {
      return key + "not a valid graph resource name (" + invalid + ")";
    }
    if (topic[0] == '~')
    {
      return key + "a private name ('~'), but object_topics are resolved in the node's namespace";
    }
  }
  const std::string search_error = search.validate();
  if (!search_error.empty())
  {
    return ns + search_error;
  }
  const std::string physics_error = physics.validate();
  if (!physics_error.empty())
  {
    return ns + physics_error;
  }
  return "";
}

core::StaticWorld NodeParameters::staticWorld() const
{
  core::StaticWorld world;
  world.ground_plane = ground_plane;
  world.ground_height = ground_height_m;
  world.objects = static_world;
  return world;
}

NodeParameters loadParameters(const ros::NodeHandle& private_nh)
{
  NodeParameters p;
  const std::string ns = private_nh.getNamespace() + "/";
  XmlRpcValue value;
  // Every key asked for is known, so a key added here is never reported as unknown.
  std::set<std::string> known;
  auto get = [&](const std::string& name) {
    known.insert(name);
    return private_nh.getParam(name, value);
  };

  if (get("world_frame"))
    p.world_frame = toString(value, ns + "world_frame");
  if (get("probability_threshold"))
    p.search.probability_threshold = toNumber(value, ns + "probability_threshold");
  if (get("time_budget_sec"))
    p.search.time_budget_sec = toNumber(value, ns + "time_budget_sec");
  if (get("max_configurations"))
  {
    const int count = toInt(value, ns + "max_configurations");
    if (count < 0)
    {
      throw ParameterError(ns + "max_configurations", "is " + std::to_string(count) + ", must be >= 0 (0: no limit)");
    }
    p.search.max_configurations = static_cast<std::size_t>(count);
  }
  if (get("max_search_memory_mb"))
    p.search.max_search_memory_mb = toNumber(value, ns + "max_search_memory_mb");
  if (get("threads"))
    p.search.threads = toInt(value, ns + "threads");
  if (get("selection"))
  {
    const std::string text = toString(value, ns + "selection");
    if (!core::parseSelection(text, &p.search.selection))
    {
      throw ParameterError(ns + "selection", "is '" + text + "', must be min_jitter or max_probability");
    }
  }
  if (get("strategy"))
  {
    const std::string text = toString(value, ns + "strategy");
    if (!core::parseStrategy(text, &p.search.strategy))
    {
      throw ParameterError(ns + "strategy", "is '" + text + "', must be fast or paper");
    }
  }
  if (get("normalise_probabilities"))
    p.search.normalise_probabilities = toBool(value, ns + "normalise_probabilities");
  // Refinement after the search (core PoseRefiner).
  if (get("refine"))
    p.search.refine.enabled = toBool(value, ns + "refine");
  if (get("refine_target"))
  {
    const std::string text = toString(value, ns + "refine_target");
    if (!core::parseRefineTarget(text, &p.search.refine.target))
      throw ParameterError(ns + "refine_target", "is '" + text + "', must be prior or posterior");
  }
  if (get("refine_max_iterations"))
  {
    const int count = toInt(value, ns + "refine_max_iterations");
    if (count < 0)
      throw ParameterError(ns + "refine_max_iterations", "is " + std::to_string(count) + ", must be >= 0");
    p.search.refine.max_iterations = static_cast<std::size_t>(count);
  }
  if (get("refine_time_limit_sec"))
    p.search.refine.time_limit_sec = toNumber(value, ns + "refine_time_limit_sec");
  if (get("show_refined_poses"))
    p.show_refined_poses = toBool(value, ns + "show_refined_poses");
  if (get("propose_hypotheses"))
  {
    // Hypotheses the search proposes itself (core ProposingSearch): a list of mean, settled.
    if (value.getType() != XmlRpcValue::TypeArray)
      throw ParameterError(ns + "propose_hypotheses", "must be a list of mean, settled; got " + typeName(value));
    std::vector<std::string> names;
    for (int k = 0; k < value.size(); ++k)
      names.push_back(toString(value[k], ns + "propose_hypotheses[" + std::to_string(k) + "]"));
    std::string bad;
    if (!core::parseProposals(names, &p.search.propose, &bad))
      throw ParameterError(ns + "propose_hypotheses", "has '" + bad + "', allowed: mean, settled");
  }
  if (get("penetration_threshold_m"))
    p.physics.penetration_threshold_m = toNumber(value, ns + "penetration_threshold_m");
  if (get("jitter_threshold"))
    p.physics.jitter_threshold = toNumber(value, ns + "jitter_threshold");
  if (get("settle_time_sec"))
    p.physics.settle_time_sec = toNumber(value, ns + "settle_time_sec");
  if (get("time_step_sec"))
    p.physics.time_step_sec = toNumber(value, ns + "time_step_sec");
  if (get("ground_plane"))
    p.ground_plane = toBool(value, ns + "ground_plane");
  if (get("ground_height_m"))
    p.ground_height_m = toNumber(value, ns + "ground_height_m");
  if (get("max_hypothesis_age_sec"))
    p.max_hypothesis_age_sec = toNumber(value, ns + "max_hypothesis_age_sec");
  if (get("max_rate_hz"))
    p.max_rate_hz = toNumber(value, ns + "max_rate_hz");
  if (get("transform_timeout_sec"))
    p.transform_timeout_sec = toNumber(value, ns + "transform_timeout_sec");
  if (get("expected_input_rate_hz"))
    p.expected_input_rate_hz = toNumber(value, ns + "expected_input_rate_hz");
  if (get("sync"))
    p.sync = toString(value, ns + "sync");
  if (get("sync_slop_sec"))
    p.sync_slop_sec = toNumber(value, ns + "sync_slop_sec");
  if (get("prefer_previous"))
    p.prefer_previous = toBool(value, ns + "prefer_previous");
  if (get("prefer_previous_distance_m"))
    p.prefer_previous_distance_m = toNumber(value, ns + "prefer_previous_distance_m");
  if (get("prefer_previous_jitter_margin_m"))
    p.prefer_previous_jitter_margin_m = toNumber(value, ns + "prefer_previous_jitter_margin_m");
  if (get("prefer_previous_probability_ratio"))
    p.prefer_previous_probability_ratio = toNumber(value, ns + "prefer_previous_probability_ratio");
  if (get("tf_rate_hz"))
    p.tf_rate_hz = toNumber(value, ns + "tf_rate_hz");
  if (get("publish_trace"))
    p.publish_trace = toBool(value, ns + "publish_trace");
  if (get("max_stamp_lead_sec"))
    p.max_stamp_lead_sec = toNumber(value, ns + "max_stamp_lead_sec");
  if (get("forget_frames_after_sec"))
    p.forget_frames_after_sec = toNumber(value, ns + "forget_frames_after_sec");
  if (get("object_queue_size"))
    p.object_queue_size = toInt(value, ns + "object_queue_size");
  if (get("object_topics"))
  {
    if (value.getType() != XmlRpcValue::TypeArray)
    {
      throw ParameterError(ns + "object_topics", "must be a list of topic names, got " + typeName(value));
    }
    for (int k = 0; k < value.size(); ++k)
    {
      p.object_topics.push_back(toString(value[k], ns + "object_topics[" + std::to_string(k) + "]"));
    }
  }
  if (get("object_models"))
    p.object_models = parseObjectModels(value, ns + "object_models");
  if (get("static_world"))
    p.static_world = parseStaticWorld(value, ns + "static_world", p.object_models);

  const std::string error = p.validate(ns);
  if (!error.empty())
  {
    throw ParameterError(error);
  }
  p.unknown_keys = unknownParameterKeys(private_nh, known);
  for (const std::string& key : p.unknown_keys)
  {
    ROS_WARN_STREAM("parameter " << key << ": unknown key, ignored (config/default.yaml lists the node's parameters)");
  }
  return p;
}

}  // namespace physics_mapper
