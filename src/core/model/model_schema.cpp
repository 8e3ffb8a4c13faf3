#include "physics_mapper/core/model/model_schema.h"

#include <cmath>

#include "physics_mapper/core/common/format_number.h"
#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/core/common/schema_error.h"
#include "physics_mapper/core/model/input_check.h"

namespace physics_mapper
{
namespace core
{
namespace
{
/** @param count the required length, or -1 for any; `key` names the list in type and length
 *  errors (it may carry a hint such as " (box [x, y, z])"). */
std::vector<double> numbers(const Value& value, const std::string& key, int count)
{
  if (!value.isList())
  {
    throw SchemaError(key, "must be a list of numbers, got " + value.typeName());
  }
  if (count >= 0 && value.size() != static_cast<std::size_t>(count))
  {
    throw SchemaError(key, "must have " + std::to_string(count) + " numbers, got " + std::to_string(value.size()));
  }
  std::vector<double> out;
  for (const Value& element : value.elements())
  {
    out.push_back(element.asNumber());
  }
  return out;
}

std::vector<double> numbers(const Value& value, int count)
{
  return numbers(value, value.key(), count);
}

void requireMap(const Value& value)
{
  if (!value.isMap())
  {
    throw SchemaError(value.key(), "must be a dictionary, got " + value.typeName());
  }
}

double requiredNumber(const Value& value, const std::string& member)
{
  return value[member].asNumber();  // operator[] throws "is required" at the member's key
}

void checkRange(double value, double min, double max, const std::string& key, const std::string& unit = "")
{
  if (!(value >= min && value <= max))
  {
    throw SchemaError(key, "is " + formatNumber(value) + unit + ", must be in [" + formatNumber(min) + ", " +
                               formatNumber(max) + "]");
  }
}

void checkPositive(double value, double max, const std::string& key, const std::string& unit = "")
{
  if (!(value > 0.0 && value <= max))
  {
    throw SchemaError(key, "is " + formatNumber(value) + unit + ", must be in (0, " + formatNumber(max) + "]");
  }
}

void checkSize(double value, const std::string& key)
{
  checkRange(value, InputCheck::kMinSize, InputCheck::kMaxSize, key, " m");
}

/** @brief The core's own model check as a last line of defence, reported with the key. */
ObjectModel checked(const ObjectModel& model, const std::string& key)
{
  try
  {
    InputCheck::checkModel(model, model.name);
  }
  catch (const InputError& error)
  {
    throw SchemaError(key, error.what());
  }
  return model;
}

const char kTypes[] = "box, sphere, cylinder, capsule or mesh";
}  // namespace

void ModelSchema::requireKnownMembers(const Value& value, const std::set<std::string>& allowed)
{
  for (const auto& member : value.members())
  {
    if (allowed.count(member.first) == 0)
    {
      std::string list;
      for (const std::string& name : allowed)
      {
        list += (list.empty() ? "" : ", ") + name;
      }
      throw SchemaError(value.memberKey(member.first), "unknown key (allowed: " + list + ")");
    }
  }
}

Pose ModelSchema::parsePose(const Value& value)
{
  Pose pose;
  if (value.has("position"))
  {
    const Value& position = value["position"];
    const std::vector<double> p = numbers(position, 3);
    for (int k = 0; k < 3; ++k)
    {
      checkRange(p[k], -InputCheck::kMaxCoordinate, InputCheck::kMaxCoordinate, position.elementKey(k), " m");
    }
    pose.position = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  const bool has_quaternion = value.has("orientation");
  const bool has_rpy = value.has("rpy");
  if (has_quaternion && has_rpy)
  {
    throw SchemaError(value.key(), "give either orientation [x, y, z, w] or rpy [r, p, y], not both");
  }
  if (has_quaternion)
  {
    const Value& orientation = value["orientation"];
    const std::vector<double> q = numbers(orientation, 4);
    const double squared_norm = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (std::abs(squared_norm - 1.0) > 0.01)
    {
      throw SchemaError(orientation.key(), "quaternion [x, y, z, w] has squared norm " + formatNumber(squared_norm) +
                                               ", must be 1 +- 0.01");
    }
    pose.orientation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
  }
  if (has_rpy)
  {
    const std::vector<double> rpy = numbers(value["rpy"], 3);
    pose.orientation = Pose::fromXyzRpy(0, 0, 0, rpy[0], rpy[1], rpy[2]).orientation;
  }
  return pose;
}

bool ModelSchema::isMeshPrimitive(const Value& value)
{
  return value.has("type") && value["type"].isString() && value["type"].asString() == "mesh";
}

std::vector<Primitive> ModelSchema::parseMeshPrimitive(const Value& value, const MeshSource& meshes)
{
  requireKnownMembers(value, {"type", "resource", "scale", "position", "orientation", "rpy"});
  if (!value.has("resource"))
  {
    throw SchemaError(value.memberKey("resource"),
                      "is required (package://<package>/<path> or file:///<absolute path>)");
  }
  const std::string resource = value["resource"].asString();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  if (value.has("scale"))
  {
    const Value& scale_value = value["scale"];
    const std::vector<double> s = numbers(scale_value, 3);
    for (int k = 0; k < 3; ++k)
    {
      if (!(s[k] > 0.0))
      {
        throw SchemaError(scale_value.elementKey(k), "is " + formatNumber(s[k]) + ", must be > 0");
      }
    }
    scale = Eigen::Vector3d(s[0], s[1], s[2]);
  }
  const Pose pose = parsePose(value);
  if (!meshes)
  {
    throw SchemaError(value.key(), "mesh primitives cannot be loaded here (no mesh loader)");
  }
  try
  {
    return meshes(resource, scale, pose);
  }
  catch (const MeshSourceError& error)
  {
    throw SchemaError(value.memberKey(error.field()), error.problem());
  }
}

Primitive ModelSchema::parsePrimitive(const Value& value)
{
  requireMap(value);
  requireKnownMembers(value, {"type", "dimensions", "position", "orientation", "rpy"});
  if (!value.has("type"))
  {
    throw SchemaError(value.memberKey("type"), std::string("is required (") + kTypes + ")");
  }
  const std::string type_name = value["type"].asString();
  Primitive::Type type;
  if (!Primitive::parseType(type_name, &type))
  {
    throw SchemaError(value.memberKey("type"), "unknown type '" + type_name + "' (" + kTypes + ")");
  }
  if (!value.has("dimensions"))
  {
    throw SchemaError(value.memberKey("dimensions"), "is required");
  }
  const Value& dimensions = value["dimensions"];
  const std::string& key = dimensions.key();
  const Pose pose = parsePose(value);
  switch (type)
  {
    case Primitive::Type::kBox:
    {
      const std::vector<double> d = numbers(dimensions, key + " (box [x, y, z])", 3);
      for (int k = 0; k < 3; ++k)
      {
        checkSize(d[k], dimensions.elementKey(k));
      }
      return Primitive::box(d[0], d[1], d[2], pose);
    }
    case Primitive::Type::kSphere:
    {
      const std::vector<double> d = numbers(dimensions, key + " (sphere [radius])", 1);
      checkSize(d[0], dimensions.elementKey(0));
      return Primitive::sphere(d[0], pose);
    }
    case Primitive::Type::kCylinder:
    case Primitive::Type::kCapsule:
    {
      const std::vector<double> d = numbers(dimensions, key + " ([radius, length])", 2);
      checkSize(d[0], dimensions.elementKey(0));
      checkSize(d[1], dimensions.elementKey(1));
      return type == Primitive::Type::kCylinder ? Primitive::cylinder(d[0], d[1], pose)
                                                : Primitive::capsule(d[0], d[1], pose);
    }
    case Primitive::Type::kConvex:
      break;  // meshes are parsed by parseMeshPrimitive
  }
  throw SchemaError(value.memberKey("type"), "unhandled type");
}

std::vector<Primitive> ModelSchema::parsePrimitives(const Value& primitives, const MeshSource& meshes)
{
  if (!primitives.isList() || primitives.size() == 0)
  {
    throw SchemaError(primitives.key(), "must be a non-empty list, got " + primitives.typeName());
  }
  if (primitives.size() > static_cast<std::size_t>(InputCheck::kMaxPrimitivesPerObject))
  {
    throw SchemaError(primitives.key(), "has " + std::to_string(primitives.size()) + " entries, at most " +
                                            std::to_string(InputCheck::kMaxPrimitivesPerObject) + " allowed");
  }
  std::vector<Primitive> out;
  for (const Value& entry : primitives.elements())
  {
    if (isMeshPrimitive(entry))
    {
      const std::vector<Primitive> parts = parseMeshPrimitive(entry, meshes);
      out.insert(out.end(), parts.begin(), parts.end());
      continue;
    }
    out.push_back(parsePrimitive(entry));
  }
  return out;
}

ObjectModel ModelSchema::parseGenerator(const std::string& name, const Value& value, ObjectModel model)
{
  const std::string generator = value["generator"].asString();
  if (generator == "square_hole_block")
  {
    requireKnownMembers(value, {"mass", "friction", "color", "generator", "outer_size", "hole_size", "height"});
    const double outer = requiredNumber(value, "outer_size");
    const double hole = requiredNumber(value, "hole_size");
    const double height = requiredNumber(value, "height");
    checkSize(outer, value.memberKey("outer_size"));
    checkSize(hole, value.memberKey("hole_size"));
    checkSize(height, value.memberKey("height"));
    if (hole + 2.0 * InputCheck::kMinSize > outer)
    {
      throw SchemaError(
          value.memberKey("hole_size"),
          "is " + formatNumber(hole) + " m, must be smaller than outer_size " + formatNumber(outer) + " m");
    }
    model.primitives = StaticObject::squareHoleBlock(name, outer, hole, height).primitives;
  }
  else if (generator == "v_groove")
  {
    requireKnownMembers(value,
                        {"mass", "friction", "color", "generator", "slope_rad", "face_length", "width", "thickness"});
    const double slope = requiredNumber(value, "slope_rad");
    const double face_length = requiredNumber(value, "face_length");
    const double width = requiredNumber(value, "width");
    const double thickness = requiredNumber(value, "thickness");
    if (!(slope > 0.0 && slope < M_PI / 2.0))
    {
      throw SchemaError(value.memberKey("slope_rad"), "is " + formatNumber(slope) + " rad, must be in (0, pi/2)");
    }
    checkSize(face_length, value.memberKey("face_length"));
    checkSize(width, value.memberKey("width"));
    checkSize(thickness, value.memberKey("thickness"));
    model.primitives = StaticObject::vGroove(name, slope, face_length, width, thickness).primitives;
  }
  else
  {
    throw SchemaError(value.memberKey("generator"),
                      "unknown generator '" + generator + "' (known: square_hole_block, v_groove)");
  }
  return model;
}

ObjectModel ModelSchema::parseObjectModel(const std::string& name, const Value& value, const MeshSource& meshes)
{
  requireMap(value);
  ObjectModel model;
  model.name = name;
  if (value.has("mass"))
  {
    model.mass = value["mass"].asNumber();
    checkPositive(model.mass, InputCheck::kMaxMass, value.memberKey("mass"), " kg");
  }
  if (value.has("friction"))
  {
    model.friction = value["friction"].asNumber();
    checkRange(model.friction, 0.0, InputCheck::kMaxFriction, value.memberKey("friction"));
  }
  if (value.has("color"))
  {
    const Value& color_value = value["color"];
    const std::vector<double> color = numbers(color_value, -1);
    if (color.size() != 3 && color.size() != 4)
    {
      throw SchemaError(color_value.key(),
                        "must be [r, g, b] or [r, g, b, a], got " + std::to_string(color.size()) + " numbers");
    }
    for (std::size_t k = 0; k < color.size(); ++k)
    {
      checkRange(color[k], 0.0, 1.0, color_value.elementKey(k));
      model.color[k] = static_cast<float>(color[k]);
    }
    if (color.size() == 3)
    {
      model.color[3] = 1.0F;
    }
  }
  const bool has_primitives = value.has("primitives");
  const bool has_generator = value.has("generator");
  if (has_primitives == has_generator)
  {
    throw SchemaError(value.key(), "needs exactly one of 'primitives' (a list) and 'generator'");
  }
  if (has_generator)
  {
    return checked(parseGenerator(name, value, model), value.key());
  }
  requireKnownMembers(value, {"mass", "friction", "color", "primitives"});
  model.primitives = parsePrimitives(value["primitives"], meshes);
  return checked(model, value.key());
}

ModelLibrary ModelSchema::parseObjectModels(const Value& value, const MeshSource& meshes)
{
  ModelLibrary models;
  if (value.isList() && value.size() == 0)
  {
    return models;  // `object_models: []` is an empty library
  }
  requireMap(value);
  for (const auto& member : value.members())
  {
    models[member.first] = parseObjectModel(member.first, member.second, meshes);
  }
  return models;
}

std::vector<StaticObject> ModelSchema::parseStaticWorld(const Value& value, const ModelLibrary& models,
                                                        const MeshSource& meshes)
{
  std::vector<StaticObject> objects;
  if (!value.isList())
  {
    throw SchemaError(value.key(), "must be a list of {id, model | primitives, pose}, got " + value.typeName());
  }
  std::set<std::string> ids;
  for (const Value& entry : value.elements())
  {
    requireMap(entry);
    requireKnownMembers(entry, {"id", "model", "primitives", "pose", "friction"});
    StaticObject object;
    object.id = entry["id"].asString();
    const std::string id_key = entry.memberKey("id");
    if (object.id.empty())
    {
      throw SchemaError(id_key, "must not be empty");
    }
    if (object.id == kGroundObjectId)
    {
      throw SchemaError(id_key, "'ground' is reserved for the ground plane (see ground_plane)");
    }
    if (!ids.insert(object.id).second)
    {
      throw SchemaError(id_key, "duplicate id '" + object.id + "'");
    }
    const bool has_model = entry.has("model");
    if (has_model == entry.has("primitives"))
    {
      throw SchemaError(entry.key(), "needs exactly one of 'model' and 'primitives'");
    }
    if (has_model)
    {
      const std::string model_name = entry["model"].asString();
      const auto found = models.find(model_name);
      if (found == models.end())
      {
        throw SchemaError(entry.memberKey("model"), "unknown model '" + model_name + "' (not in object_models)");
      }
      object.primitives = found->second.primitives;
      object.friction = found->second.friction;
    }
    else
    {
      ObjectModel inline_model;
      inline_model.name = object.id;
      inline_model.primitives = parsePrimitives(entry["primitives"], meshes);
      object.primitives = checked(inline_model, entry.key()).primitives;
    }
    if (entry.has("friction"))
    {
      object.friction = entry["friction"].asNumber();
      checkRange(object.friction, 0.0, InputCheck::kMaxFriction, entry.memberKey("friction"));
    }
    if (entry.has("pose"))
    {
      const Value& pose = entry["pose"];
      requireMap(pose);
      requireKnownMembers(pose, {"position", "orientation", "rpy"});
      object.pose = parsePose(pose);
    }
    objects.push_back(object);
  }
  return objects;
}

}  // namespace core
}  // namespace physics_mapper
