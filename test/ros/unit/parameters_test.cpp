// XmlRpc parsing of the node's parameters and per-call overrides (no roscore needed).
#include "physics_mapper/ros/parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "physics_mapper/ros/mapper_node.h"

namespace physics_mapper
{
namespace
{
using XmlRpc::XmlRpcValue;

XmlRpcValue list(std::initializer_list<double> values)
{
  XmlRpcValue v;
  v.setSize(static_cast<int>(values.size()));
  int k = 0;
  for (double x : values)
  {
    v[k++] = x;
  }
  return v;
}

XmlRpcValue boxPrimitive(std::initializer_list<double> dimensions)
{
  XmlRpcValue p;
  p["type"] = "box";
  p["dimensions"] = list(dimensions);
  return p;
}

XmlRpcValue cubeModel()
{
  XmlRpcValue m;
  m["mass"] = 1.0;
  m["friction"] = 0.8;
  m["color"] = list({0.2, 0.4, 0.9, 1.0});
  m["primitives"].setSize(1);
  m["primitives"][0] = boxPrimitive({0.2, 0.2, 0.2});
  return m;
}

/** @brief The message of the ParameterError thrown by `f`. */
template <typename F>
std::string parameterErrorOf(F f)
{
  try
  {
    f();
  }
  catch (const ParameterError& error)
  {
    return error.what();
  }
  ADD_FAILURE() << "no ParameterError thrown";
  return "";
}

bool contains(const std::string& text, const std::string& word)
{
  return text.find(word) != std::string::npos;
}

TEST(Parameters, DefaultsAreValid)
{
  const NodeParameters p;
  EXPECT_EQ(p.validate(), "");
  EXPECT_EQ(p.world_frame, "map");
  EXPECT_DOUBLE_EQ(p.physics.penetration_threshold_m, 0.005);
  EXPECT_DOUBLE_EQ(p.physics.jitter_threshold, 0.02);
  EXPECT_DOUBLE_EQ(p.physics.settle_time_sec, 0.5);
  EXPECT_DOUBLE_EQ(p.max_rate_hz, 2.0);
  EXPECT_TRUE(p.staticWorld().ground_plane);
}

TEST(Parameters, TheNodeBoundsJitterByDefaultUnlikeTheCore)
{
  EXPECT_TRUE(NodeParameters().search.jitter_bound);
  EXPECT_FALSE(core::SearchParameters().jitter_bound);
  EXPECT_EQ(NodeParameters::fields().get("jitter_bound").get(NodeParameters()), core::Value::boolean(true));
}

TEST(Parameters, EveryKeyIsListedOnce)
{
  std::set<std::string> names;
  for (const auto& field : NodeParameters::fields().fields())
  {
    EXPECT_TRUE(names.insert(field.name()).second) << field.name();
  }
  // The node's own, and the core's it exposes; not those it leaves at the core's defaults.
  for (const char* name : {"world_frame", "object_models", "static_world", "time_budget_sec", "refine_target",
                           "propose_hypotheses", "time_step_sec"})
  {
    EXPECT_EQ(names.count(name), 1U) << name;
  }
  for (const char* name : {"gravity", "seed", "early_verdicts", "refine_step_fraction", "propose_mean_share"})
  {
    EXPECT_EQ(names.count(name), 0U) << name;
  }
}

TEST(Parameters, MessagesNameTheValueAndTheRange)
{
  NodeParameters p;
  p.max_rate_hz = 0.0;
  EXPECT_EQ(p.validate("/n/"), "/n/max_rate_hz is 0: must be > 0 Hz");
  p = NodeParameters();
  p.sync = "never";
  EXPECT_EQ(p.validate(), "~sync is 'never': must be latest or stamp");
  p = NodeParameters();
  p.world_frame = "/map";
  EXPECT_EQ(p.validate(), "~world_frame is '/map': must be a non-empty frame id without a leading '/'");
  p = NodeParameters();
  p.search.time_budget_sec = 5000.0;
  EXPECT_EQ(p.validate(), "~time_budget_sec is 5000, must be in (0, 3600] s");
}

TEST(Parameters, ValidateNamesTheParameter)
{
  NodeParameters p;
  p.max_rate_hz = 0.0;
  EXPECT_TRUE(contains(p.validate("/physics_mapper/"), "/physics_mapper/max_rate_hz"));
  p = NodeParameters();
  p.world_frame = "/map";
  EXPECT_TRUE(contains(p.validate(), "world_frame"));
  p = NodeParameters();
  p.physics.jitter_threshold = -1.0;
  EXPECT_TRUE(contains(p.validate("~"), "~jitter_threshold"));
  p = NodeParameters();
  p.search.time_budget_sec = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(p.validate(), "time_budget_sec"));
  p = NodeParameters();
  p.object_topics = {"a", "a"};
  EXPECT_TRUE(contains(p.validate(), "object_topics[1]"));
  p = NodeParameters();
  p.expected_input_rate_hz = -1.0;
  EXPECT_TRUE(contains(p.validate(), "~expected_input_rate_hz"));
  p.expected_input_rate_hz = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(p.validate(), "~expected_input_rate_hz"));
  p.expected_input_rate_hz = 10.0;
  EXPECT_EQ(p.validate(), "");
}

TEST(Parameters, ObjectTopicsMustBeValidNames)
{
  // NodeHandle::subscribe() throws ros::InvalidNameException on these, which aborted the node.
  NodeParameters p;
  p.object_topics = {"/perception/cube_0", "perception/cube_1", "cube_2"};
  EXPECT_EQ(p.validate(), "");
  for (const char* bad : {"per ception", "1cube", "/perception/cube-0", "~cube"})
  {
    p.object_topics = {"/perception/cube_0", bad};
    const std::string error = p.validate("/physics_mapper/");
    EXPECT_TRUE(contains(error, "/physics_mapper/object_topics[1]")) << bad << ": " << error;
    EXPECT_TRUE(contains(error, bad)) << error;
  }
}

TEST(Parameters, ParsesAPrimitiveModel)
{
  XmlRpcValue m = cubeModel();
  m["primitives"].setSize(2);
  XmlRpcValue cylinder;
  cylinder["type"] = "cylinder";
  cylinder["dimensions"] = list({0.05, 0.3});
  cylinder["position"] = list({0.0, 0.0, 0.25});
  cylinder["rpy"] = list({M_PI / 2, 0.0, 0.0});
  m["primitives"][1] = cylinder;
  const core::ObjectModel model = parseObjectModel("thing", m, "/n/object_models/thing");
  EXPECT_EQ(model.name, "thing");
  ASSERT_EQ(model.primitives.size(), 2U);
  EXPECT_EQ(model.primitives[1].type, core::Primitive::Type::kCylinder);
  EXPECT_DOUBLE_EQ(model.primitives[1].dimensions.x(), 0.05);
  EXPECT_DOUBLE_EQ(model.primitives[1].dimensions.y(), 0.3);
  EXPECT_DOUBLE_EQ(model.primitives[1].pose.position.z(), 0.25);
  EXPECT_NEAR(model.primitives[1].pose.orientation.x(), std::sqrt(0.5), 1e-12);
  EXPECT_FLOAT_EQ(model.color[2], 0.9F);
  EXPECT_DOUBLE_EQ(model.mass, 1.0);
}

TEST(Parameters, ParsesGenerators)
{
  XmlRpcValue hole;
  hole["generator"] = "square_hole_block";
  hole["outer_size"] = 0.2;
  hole["hole_size"] = 0.05;
  hole["height"] = 0.1;
  EXPECT_EQ(parseObjectModel("block", hole, "k").primitives.size(), 4U);
  XmlRpcValue groove;
  groove["generator"] = "v_groove";
  groove["slope_rad"] = 0.3;
  groove["face_length"] = 0.4;
  groove["width"] = 0.3;
  groove["thickness"] = 0.05;
  EXPECT_EQ(parseObjectModel("groove", groove, "k").primitives.size(), 2U);
}

TEST(Parameters, ModelErrorsNameTheFullKey)
{
  const std::string key = "/physics_mapper/object_models/cube";
  XmlRpcValue m = cubeModel();
  m["primitives"][0]["dimensions"] = list({0.2, 0.2});
  EXPECT_TRUE(contains(parameterErrorOf([&] { parseObjectModel("cube", m, key); }), key + "/primitives[0]/dimensions"));
  m = cubeModel();
  m["primitives"][0]["dimensions"] = list({0.2, -0.2, 0.2});
  EXPECT_TRUE(
      contains(parameterErrorOf([&] { parseObjectModel("cube", m, key); }), key + "/primitives[0]/dimensions[1]"));
  m = cubeModel();
  m["primitives"][0]["type"] = "cone";
  EXPECT_TRUE(contains(parameterErrorOf([&] { parseObjectModel("cube", m, key); }), key + "/primitives[0]/type"));
  m = cubeModel();
  m["mass"] = -1.0;
  EXPECT_TRUE(contains(parameterErrorOf([&] { parseObjectModel("cube", m, key); }), key + "/mass"));
  m = cubeModel();
  m["mass"] = "heavy";
  EXPECT_TRUE(contains(parameterErrorOf([&] { parseObjectModel("cube", m, key); }), "must be a number"));
  m = cubeModel();
  m["colour"] = list({1, 0, 0});
  EXPECT_TRUE(contains(parameterErrorOf([&] { parseObjectModel("cube", m, key); }), key + "/colour"));
  m = cubeModel();
  m["color"] = list({1.5, 0, 0});
  EXPECT_TRUE(contains(parameterErrorOf([&] { parseObjectModel("cube", m, key); }), key + "/color[0]"));
  m = cubeModel();
  m["primitives"][0]["orientation"] = list({0, 0, 0, 0});
  EXPECT_TRUE(
      contains(parameterErrorOf([&] { parseObjectModel("cube", m, key); }), key + "/primitives[0]/orientation"));
  m = cubeModel();
  m["generator"] = "v_groove";
  EXPECT_TRUE(contains(parameterErrorOf([&] { parseObjectModel("cube", m, key); }), "exactly one"));
  XmlRpcValue hole;
  hole["generator"] = "square_hole_block";
  hole["outer_size"] = 0.2;
  hole["hole_size"] = 0.3;
  hole["height"] = 0.1;
  EXPECT_TRUE(contains(parameterErrorOf([&] { parseObjectModel("b", hole, key); }), key + "/hole_size"));
  hole["generator"] = "torus";
  EXPECT_TRUE(contains(parameterErrorOf([&] { parseObjectModel("b", hole, key); }), key + "/generator"));
}

TEST(Parameters, ParsesTheStaticWorld)
{
  ModelLibrary models;
  models["cube"] = parseObjectModel("cube", cubeModel(), "k");
  XmlRpcValue world;
  world.setSize(2);
  world[0]["id"] = "base";
  world[0]["model"] = "cube";
  world[0]["pose"]["position"] = list({1.0, 2.0, 0.1});
  world[0]["pose"]["orientation"] = list({0.0, 0.0, 0.0, 1.0});
  world[1]["id"] = "wall";
  world[1]["primitives"].setSize(1);
  world[1]["primitives"][0] = boxPrimitive({1.0, 0.1, 1.0});
  world[1]["friction"] = 0.3;
  const std::vector<core::StaticObject> objects = parseStaticWorld(world, "/n/static_world", models);
  ASSERT_EQ(objects.size(), 2U);
  EXPECT_EQ(objects[0].id, "base");
  EXPECT_DOUBLE_EQ(objects[0].pose.position.y(), 2.0);
  EXPECT_DOUBLE_EQ(objects[0].friction, 0.8);
  EXPECT_EQ(objects[1].primitives.size(), 1U);
  EXPECT_DOUBLE_EQ(objects[1].friction, 0.3);

  world[1]["id"] = "base";
  EXPECT_TRUE(
      contains(parameterErrorOf([&] { parseStaticWorld(world, "/n/static_world", models); }), "/n/static_world[1]/id"));
  world[1]["id"] = "ground";  // the ground plane's name
  const std::string ground = parameterErrorOf([&] { parseStaticWorld(world, "/n/static_world", models); });
  EXPECT_TRUE(contains(ground, "/n/static_world[1]/id")) << ground;
  EXPECT_TRUE(contains(ground, "reserved")) << ground;
  world[1]["id"] = "wall";
  world[0]["model"] = "sofa";
  EXPECT_TRUE(contains(parameterErrorOf([&] { parseStaticWorld(world, "/n/static_world", models); }),
                       "/n/static_world[0]/model"));
}

TEST(Parameters, RequestOverrides)
{
  ValidateConfiguration::Request request;
  NodeParameters p;
  EXPECT_EQ(applyOverrides(request, &p), "");  // all defaults: the node's parameters
  EXPECT_DOUBLE_EQ(p.search.time_budget_sec, 1.0);
  EXPECT_EQ(p.search.selection, core::Selection::kMinJitter);

  request.time_budget_sec = 3.0;
  request.jitter_threshold = 0.01;
  request.max_configurations = 7;
  request.selection = "max_probability";
  request.strategy = "paper";
  request.probability_threshold = -1.0;  // <= 0: not an override
  EXPECT_EQ(applyOverrides(request, &p), "");
  EXPECT_DOUBLE_EQ(p.search.time_budget_sec, 3.0);
  EXPECT_DOUBLE_EQ(p.physics.jitter_threshold, 0.01);
  EXPECT_EQ(p.search.max_configurations, 7U);
  EXPECT_EQ(p.search.selection, core::Selection::kMaxProbability);
  EXPECT_EQ(p.search.strategy, core::Strategy::kPaper);
  EXPECT_DOUBLE_EQ(p.search.probability_threshold, 0.0);

  ValidateConfiguration::Request bad;
  bad.settle_time_sec = std::numeric_limits<double>::infinity();
  NodeParameters q;
  EXPECT_TRUE(contains(applyOverrides(bad, &q), "settle_time_sec"));
  bad = ValidateConfiguration::Request();
  bad.strategy = "greedy";
  EXPECT_TRUE(contains(applyOverrides(bad, &q), "strategy"));
  bad = ValidateConfiguration::Request();
  bad.penetration_threshold_m = 5.0;  // beyond PhysicsParameters' range
  EXPECT_TRUE(contains(applyOverrides(bad, &q), "penetration_threshold_m"));
}

}  // namespace
}  // namespace physics_mapper
