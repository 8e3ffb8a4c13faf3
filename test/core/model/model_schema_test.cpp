// The one parser of the model schema (ModelSchema over Value trees): good input, and each error
// with the full key path of the bad value.
#include "physics_mapper/core/model/model_schema.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "physics_mapper/core/common/schema_error.h"

namespace physics_mapper
{
namespace core
{
namespace
{
Value numbers(std::initializer_list<double> values)
{
  Value out = Value::list();
  for (double v : values)
    out.append(Value::number(v));
  return out;
}

Value box(std::initializer_list<double> dimensions)
{
  Value out = Value::map();
  out.set("type", Value::string("box"));
  out.set("dimensions", numbers(dimensions));
  return out;
}

/** {mass: 1, friction: 0.5, color: [..], primitives: [box 0.2]} as the tree of `object_models.cube`. */
Value cube()
{
  Value out = Value::map();
  out.set("mass", Value::integer(1));
  out.set("friction", Value::number(0.5));
  out.set("color", numbers({0.2, 0.4, 0.9}));
  out.set("primitives", Value::list()).append(box({0.2, 0.2, 0.2}));
  return out;
}

/** The tree `object_models: {cube: model}` with '.' between keys. */
Value library(const Value& model)
{
  Value out = Value::map("object_models", '.');
  out.set("cube", model);
  return out;
}

/** The SchemaError of parsing `model` as object_models.cube. */
SchemaError errorOf(const Value& model, const MeshSource& meshes = MeshSource())
{
  try
  {
    ModelSchema::parseObjectModels(library(model), meshes);
  }
  catch (const SchemaError& error)
  {
    return error;
  }
  ADD_FAILURE() << "no SchemaError";
  return SchemaError("", "");
}
}  // namespace

TEST(ModelSchemaTest, ParsesAModelWithItsFields)
{
  const ModelLibrary models = ModelSchema::parseObjectModels(library(cube()), MeshSource());
  ASSERT_EQ(models.count("cube"), 1U);
  const ObjectModel& m = models.at("cube");
  EXPECT_EQ(m.name, "cube");
  EXPECT_DOUBLE_EQ(m.mass, 1.0);
  EXPECT_DOUBLE_EQ(m.friction, 0.5);
  EXPECT_FLOAT_EQ(m.color[2], 0.9F);
  EXPECT_FLOAT_EQ(m.color[3], 1.0F);  // [r, g, b] is opaque
  ASSERT_EQ(m.primitives.size(), 1U);
  EXPECT_EQ(m.primitives[0].type, Primitive::Type::kBox);
  EXPECT_DOUBLE_EQ(m.primitives[0].dimensions.x(), 0.2);
}

TEST(ModelSchemaTest, ParsesPosesOfPrimitivesAndEveryType)
{
  Value model = cube();
  Value& primitives = model.set("primitives", Value::list());
  Value sphere = Value::map();
  sphere.set("type", Value::string("sphere"));
  sphere.set("dimensions", numbers({0.05}));
  sphere.set("position", numbers({0.0, 0.0, 0.3}));
  sphere.set("rpy", numbers({0.0, 0.0, 1.0}));
  primitives.append(sphere);
  Value capsule = Value::map();
  capsule.set("type", Value::string("capsule"));
  capsule.set("dimensions", numbers({0.02, 0.1}));
  capsule.set("orientation", numbers({0.0, 0.0, 0.0, 1.0}));
  primitives.append(capsule);
  const ObjectModel m = ModelSchema::parseObjectModel("thing", model, MeshSource());
  ASSERT_EQ(m.primitives.size(), 2U);
  EXPECT_EQ(m.primitives[0].type, Primitive::Type::kSphere);
  EXPECT_DOUBLE_EQ(m.primitives[0].pose.position.z(), 0.3);
  EXPECT_NEAR(m.primitives[0].pose.orientation.angularDistance(Eigen::Quaterniond::Identity()), 1.0, 1e-9);
  EXPECT_EQ(m.primitives[1].type, Primitive::Type::kCapsule);
}

TEST(ModelSchemaTest, GeneratorsMakeTheReportsStaticObjects)
{
  Value block = Value::map("object_models.block", '.');
  block.set("generator", Value::string("square_hole_block"));
  block.set("outer_size", Value::number(0.2));
  block.set("hole_size", Value::number(0.05));
  block.set("height", Value::number(0.1));
  EXPECT_EQ(ModelSchema::parseObjectModel("block", block, MeshSource()).primitives.size(), 4U);
  block.set("hole_size", Value::number(0.3));
  try
  {
    ModelSchema::parseObjectModel("block", block, MeshSource());
    ADD_FAILURE() << "hole larger than the block accepted";
  }
  catch (const SchemaError& e)
  {
    EXPECT_EQ(e.key(), "object_models.block.hole_size");
  }
}

TEST(ModelSchemaTest, EachErrorNamesTheKeyOfTheBadValue)
{
  struct Case
  {
    std::string what;
    Value model;
    std::string key;
    std::string problem;
  };
  std::vector<Case> cases;
  Value m = cube();
  m.set("colour", numbers({1, 0, 0}));
  cases.push_back({"misspelt key", m, "object_models.cube.colour", "unknown key"});
  m = cube();
  m.set("mass", Value::string("heavy"));
  cases.push_back({"mass of the wrong type", m, "object_models.cube.mass", "must be a number, got a string"});
  m = cube();
  m.set("mass", Value::number(-1.0));
  cases.push_back({"negative mass", m, "object_models.cube.mass", "must be in (0"});
  m = cube();
  m.set("color", numbers({2.0, 0.0, 0.0}));
  cases.push_back({"colour out of range", m, "object_models.cube.color[0]", "must be in [0, 1]"});
  m = cube();
  m.set("primitives", Value::list()).append(box({0.2, 0.0, 0.2}));
  cases.push_back({"zero size", m, "object_models.cube.primitives[0].dimensions[1]", "must be in ["});
  m = cube();
  m.set("primitives", Value::list()).append(box({0.2, 0.2}));
  cases.push_back(
      {"two box dimensions", m, "object_models.cube.primitives[0].dimensions (box [x, y, z])", "must have 3 numbers"});
  m = cube();
  Value bad_type = box({0.2, 0.2, 0.2});
  bad_type.set("type", Value::string("cone"));
  m.set("primitives", Value::list()).append(bad_type);
  cases.push_back({"unknown type", m, "object_models.cube.primitives[0].type", "unknown type 'cone'"});
  m = cube();
  Value bad_dimension_key = Value::map();
  bad_dimension_key.set("type", Value::string("box"));
  bad_dimension_key.set("dimension", numbers({0.1, 0.1, 0.1}));
  m.set("primitives", Value::list()).append(bad_dimension_key);
  cases.push_back({"misspelt dimensions", m, "object_models.cube.primitives[0].dimension", "unknown key"});
  m = cube();
  Value both = box({0.2, 0.2, 0.2});
  both.set("rpy", numbers({0, 0, 0}));
  both.set("orientation", numbers({0, 0, 0, 1}));
  m.set("primitives", Value::list()).append(both);
  cases.push_back({"orientation and rpy", m, "object_models.cube.primitives[0]", "not both"});
  m = cube();
  Value unnormalised = box({0.2, 0.2, 0.2});
  unnormalised.set("orientation", numbers({0, 0, 0, 2}));
  m.set("primitives", Value::list()).append(unnormalised);
  cases.push_back({"quaternion not unit", m, "object_models.cube.primitives[0].orientation", "squared norm 4"});
  m = cube();
  m.set("primitives", Value::list());
  cases.push_back({"no primitives", m, "object_models.cube.primitives", "must be a non-empty list"});
  m = cube();
  m.set("generator", Value::string("v_groove"));
  cases.push_back({"primitives and generator", m, "object_models.cube", "exactly one of"});
  m = cube();
  m.set("primitives", Value::list()).append(Value::number(1.0));
  cases.push_back({"primitive not a map", m, "object_models.cube.primitives[0]", "must be a dictionary, got a number"});
  m = cube();
  m.set("friction", Value::number(std::numeric_limits<double>::infinity()));
  cases.push_back({"infinite friction", m, "object_models.cube.friction", "must be finite"});
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.what);
    const SchemaError error = errorOf(c.model);
    EXPECT_EQ(error.key(), c.key) << error.what();
    EXPECT_NE(error.problem().find(c.problem), std::string::npos) << error.what();
    EXPECT_EQ(std::string(error.what()), error.key() + ": " + error.problem());
  }
}

TEST(ModelSchemaTest, MeshPrimitivesGoThroughTheMeshSourceAndItsErrorsGetTheKey)
{
  Value model = cube();
  Value mesh = Value::map();
  mesh.set("type", Value::string("mesh"));
  mesh.set("resource", Value::string("file:///m.stl"));
  mesh.set("scale", numbers({2.0, 2.0, 2.0}));
  model.set("primitives", Value::list()).append(mesh);
  std::string asked;
  const MeshSource two_parts = [&](const std::string& resource, const Eigen::Vector3d& scale, const Pose& pose)
  {
    asked = resource;
    return std::vector<Primitive>{Primitive::box(0.1 * scale.x(), 0.1, 0.1, pose), Primitive::sphere(0.05, pose)};
  };
  const ObjectModel m = ModelSchema::parseObjectModel("cube", model, two_parts);
  EXPECT_EQ(asked, "file:///m.stl");
  ASSERT_EQ(m.primitives.size(), 2U);
  EXPECT_DOUBLE_EQ(m.primitives[0].dimensions.x(), 0.2);

  const MeshSource failing = [](const std::string&, const Eigen::Vector3d&, const Pose&) -> std::vector<Primitive>
  { throw MeshSourceError("parts[2]", "is too thin"); };
  SchemaError error = errorOf(model, failing);
  EXPECT_EQ(error.key(), "object_models.cube.primitives[0].parts[2]");
  EXPECT_EQ(error.problem(), "is too thin");
  EXPECT_EQ(errorOf(model).key(), "object_models.cube.primitives[0]") << "no mesh source";

  mesh.set("scale", numbers({1.0, 0.0, 1.0}));
  model.set("primitives", Value::list()).append(mesh);
  EXPECT_EQ(errorOf(model, two_parts).key(), "object_models.cube.primitives[0].scale[1]");
  Value no_resource = Value::map();
  no_resource.set("type", Value::string("mesh"));
  model.set("primitives", Value::list()).append(no_resource);
  EXPECT_EQ(errorOf(model, two_parts).key(), "object_models.cube.primitives[0].resource");
}

TEST(ModelSchemaTest, StaticWorldEntriesReferToModelsOrHoldPrimitives)
{
  const ModelLibrary models = ModelSchema::parseObjectModels(library(cube()), MeshSource());
  Value world = Value::list("static_world", '/');
  Value table = Value::map();
  table.set("id", Value::string("table"));
  table.set("model", Value::string("cube"));
  table.set("friction", Value::number(0.3));
  table.set("pose", Value::map()).set("position", numbers({1.0, 0.0, 0.1}));
  world.append(table);
  Value wall = Value::map();
  wall.set("id", Value::string("wall"));
  wall.set("primitives", Value::list()).append(box({0.1, 1.0, 0.5}));
  world.append(wall);
  const std::vector<StaticObject> objects = ModelSchema::parseStaticWorld(world, models, MeshSource());
  ASSERT_EQ(objects.size(), 2U);
  EXPECT_EQ(objects[0].id, "table");
  EXPECT_DOUBLE_EQ(objects[0].friction, 0.3);
  EXPECT_DOUBLE_EQ(objects[0].pose.position.x(), 1.0);
  EXPECT_EQ(objects[1].primitives.size(), 1U);

  auto keyOf = [&](const Value& w)
  {
    try
    {
      ModelSchema::parseStaticWorld(w, models, MeshSource());
    }
    catch (const SchemaError& e)
    {
      return e.key() + ": " + e.problem();
    }
    return std::string("accepted");
  };
  const Value not_a_list = Value::map("static_world", '/');
  EXPECT_NE(keyOf(not_a_list).find("static_world: must be a list"), std::string::npos) << keyOf(not_a_list);
  Value twice = world;
  twice.append(table);
  EXPECT_NE(keyOf(twice).find("static_world[2]/id: duplicate id 'table'"), std::string::npos) << keyOf(twice);
  Value ground = Value::list("static_world", '/');
  ground.append(table).set("id", Value::string("ground"));
  EXPECT_NE(keyOf(ground).find("static_world[0]/id: 'ground' is reserved"), std::string::npos) << keyOf(ground);
  Value unknown = Value::list("static_world", '/');
  unknown.append(table).set("model", Value::string("sphere"));
  EXPECT_NE(keyOf(unknown).find("static_world[0]/model: unknown model 'sphere'"), std::string::npos) << keyOf(unknown);
  Value pose_typo = Value::list("static_world", '/');
  pose_typo.append(table).set("pose", Value::map()).set("positon", numbers({0, 0, 0}));
  EXPECT_NE(keyOf(pose_typo).find("static_world[0]/pose/positon: unknown key"), std::string::npos) << keyOf(pose_typo);
}

TEST(ValueTest, KeysFollowTheTreeAndTypedAccessorsNameThem)
{
  Value root = Value::map("/mapper/object_models", '/');
  Value& list = root.set("cube", Value::map()).set("primitives", Value::list());
  list.append(Value::string("x"));
  EXPECT_EQ(root["cube"]["primitives"].elements()[0].key(), "/mapper/object_models/cube/primitives[0]");
  try
  {
    root["cube"]["primitives"].elements()[0].asNumber();
    ADD_FAILURE() << "a string read as a number";
  }
  catch (const SchemaError& e)
  {
    EXPECT_STREQ(e.what(), "/mapper/object_models/cube/primitives[0]: must be a number, got a string");
  }
  try
  {
    root["sphere"];
    ADD_FAILURE() << "absent member";
  }
  catch (const SchemaError& e)
  {
    EXPECT_STREQ(e.what(), "/mapper/object_models/sphere: is required");
  }
  // A subtree moved elsewhere takes its new keys.
  Value other = Value::map("objects[0]", '.');
  other.set("model", root["cube"]);
  EXPECT_EQ(other["model"]["primitives"].elements()[0].key(), "objects[0].model.primitives[0]");
  EXPECT_TRUE(other["model"] == root["cube"]) << "equality ignores keys";
  EXPECT_EQ(Value::integer(3).asNumber(), 3.0);
  EXPECT_THROW(Value::number(3.0).asInt(), SchemaError);
}

}  // namespace core
}  // namespace physics_mapper
