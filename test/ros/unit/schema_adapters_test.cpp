// The model schema's two adapters, XmlRpc (parameter server) and JSON (batch solver), give the
// same models, the same static world and the same errors for the same input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "json_value.h"
#include "physics_mapper/core/common/schema_error.h"
#include "physics_mapper/core/model/model_schema.h"
#include "physics_mapper/ros/parameters.h"
#include "physics_mapper/ros/xmlrpc_value.h"

namespace physics_mapper
{
namespace
{
using nlohmann::json;
using XmlRpc::XmlRpcValue;

/** The XmlRpc value the parameter server would hold for `j` (test-only, independent of the
 *  adapters under test). */
XmlRpcValue toXmlRpc(const json& j)
{
  XmlRpcValue out;
  if (j.is_boolean())
    out = j.get<bool>();
  else if (j.is_number_integer())
    out = j.get<int>();
  else if (j.is_number())
    out = j.get<double>();
  else if (j.is_string())
    out = j.get<std::string>();
  else if (j.is_array())
  {
    out.setSize(static_cast<int>(j.size()));
    for (std::size_t k = 0; k < j.size(); ++k)
      out[static_cast<int>(k)] = toXmlRpc(j[k]);
  }
  else if (j.is_object())
  {
    out.begin();  // an empty struct, not an invalid value
    for (auto it = j.begin(); it != j.end(); ++it)
      out[it.key()] = toXmlRpc(it.value());
  }
  return out;
}

json models()
{
  const std::string mesh = std::string("file://") + PHYSICS_MAPPER_TEST_DATA + "/meshes/l_block.obj";
  return json::parse(R"({
    "cube": {"mass": 1, "friction": 0.8, "color": [0.2, 0.45, 0.9],
             "primitives": [{"type": "box", "dimensions": [0.2, 0.2, 0.2]}]},
    "pill": {"mass": 0.3, "primitives": [{"type": "capsule", "dimensions": [0.02, 0.1], "rpy": [0.5, 0, 0]},
                                         {"type": "sphere", "dimensions": [0.03], "position": [0, 0, 0.1],
                                          "orientation": [0, 0, 0.7071068, 0.7071068]}]},
    "groove": {"generator": "v_groove", "slope_rad": 0.3, "face_length": 0.4, "width": 0.3, "thickness": 0.05},
    "block": {"mass": 2.0, "primitives": [{"type": "mesh", "resource": ")" +
                     mesh + R"(", "scale": [0.5, 0.5, 0.5]}]}
  })");
}

json staticWorld()
{
  return json::parse(R"([
    {"id": "table", "model": "cube", "friction": 0.4, "pose": {"position": [0, 0, -0.1], "rpy": [0, 0, 0.3]}},
    {"id": "wall", "primitives": [{"type": "box", "dimensions": [0.05, 1.0, 0.3]}]}])");
}

void expectSamePrimitives(const std::vector<core::Primitive>& a, const std::vector<core::Primitive>& b)
{
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k)
  {
    SCOPED_TRACE("primitive " + std::to_string(k));
    EXPECT_EQ(a[k].type, b[k].type);
    EXPECT_EQ(a[k].dimensions, b[k].dimensions);
    EXPECT_EQ(a[k].pose.position, b[k].pose.position);
    EXPECT_EQ(a[k].pose.orientation.coeffs(), b[k].pose.orientation.coeffs());
    EXPECT_EQ(a[k].mesh_resource, b[k].mesh_resource);
    EXPECT_EQ(a[k].mesh_part, b[k].mesh_part);
    ASSERT_EQ(static_cast<bool>(a[k].hull), static_cast<bool>(b[k].hull));
    if (a[k].hull)
    {
      EXPECT_EQ(a[k].hull->vertices, b[k].hull->vertices);
    }
  }
}

/** "key: problem" of the error of `parse`, or "accepted". */
template <class Parse>
std::string errorOf(Parse parse)
{
  try
  {
    parse();
  }
  catch (const core::SchemaError& e)
  {
    return e.what();
  }
  catch (const ParameterError& e)
  {
    return e.what();
  }
  return "accepted";
}
}  // namespace

TEST(SchemaAdaptersTest, XmlRpcAndJsonGiveIdenticalModelsAndStaticWorlds)
{
  const core::Value from_xmlrpc = valueFromXmlRpc(toXmlRpc(models()), "/mapper/object_models");
  const core::Value from_json = tools::valueFromJson(models(), "object_models");
  EXPECT_TRUE(from_xmlrpc == from_json) << "the trees differ";
  const core::ModelLibrary a = core::ModelSchema::parseObjectModels(from_xmlrpc, rosMeshSource());
  const core::ModelLibrary b = core::ModelSchema::parseObjectModels(from_json, tools::fileMeshSource());
  // And the node's own entry point (parameters.h) gives the same.
  const ModelLibrary c = parseObjectModels(toXmlRpc(models()), "/mapper/object_models");
  ASSERT_EQ(a.size(), 4U);
  ASSERT_EQ(b.size(), a.size());
  ASSERT_EQ(c.size(), a.size());
  for (const auto& entry : a)
  {
    SCOPED_TRACE(entry.first);
    for (const ModelLibrary* other : {&b, &c})
    {
      const core::ObjectModel& m = other->at(entry.first);
      EXPECT_EQ(m.name, entry.second.name);
      EXPECT_EQ(m.mass, entry.second.mass);
      EXPECT_EQ(m.friction, entry.second.friction);
      EXPECT_EQ(m.color, entry.second.color);
      expectSamePrimitives(m.primitives, entry.second.primitives);
    }
  }
  EXPECT_GT(a.at("block").primitives.size(), 1U) << "the L block is two convex parts";

  const std::vector<core::StaticObject> wa = core::ModelSchema::parseStaticWorld(
      valueFromXmlRpc(toXmlRpc(staticWorld()), "/mapper/static_world"), a, rosMeshSource());
  const std::vector<core::StaticObject> wb = core::ModelSchema::parseStaticWorld(
      tools::valueFromJson(staticWorld(), "static_world"), b, tools::fileMeshSource());
  ASSERT_EQ(wa.size(), 2U);
  ASSERT_EQ(wb.size(), 2U);
  for (std::size_t k = 0; k < wa.size(); ++k)
  {
    EXPECT_EQ(wa[k].id, wb[k].id);
    EXPECT_EQ(wa[k].friction, wb[k].friction);
    EXPECT_EQ(wa[k].pose.position, wb[k].pose.position);
    EXPECT_EQ(wa[k].pose.orientation.coeffs(), wb[k].pose.orientation.coeffs());
    expectSamePrimitives(wa[k].primitives, wb[k].primitives);
  }
}

TEST(SchemaAdaptersTest, BothAdaptersRejectTheSameInputAtTheSameKey)
{
  for (const char* bad : {R"({"cube": {"mass": 1, "primitives": [{"type": "box", "dimension": [0.1, 0.1, 0.1]}]}})",
                          R"({"cube": {"mass": "heavy", "primitives": [{"type": "sphere", "dimensions": [0.1]}]}})",
                          R"({"cube": {"primitives": [{"type": "box", "dimensions": [0.1, 0.1]}]}})",
                          R"({"cube": {"primitives": [{"type": "mesh", "resource": "file:///no/such/mesh.stl"}]}})"})
  {
    SCOPED_TRACE(bad);
    const json input = json::parse(bad);
    std::string from_xmlrpc = errorOf([&] { parseObjectModels(toXmlRpc(input), "object_models"); });
    const std::string from_json = errorOf(
        [&] {
          core::ModelSchema::parseObjectModels(tools::valueFromJson(input, "object_models"), tools::fileMeshSource());
        });
    ASSERT_EQ(from_xmlrpc.rfind("parameter ", 0), 0U) << from_xmlrpc;
    from_xmlrpc = from_xmlrpc.substr(std::string("parameter ").size());
    // The same message, but for the separator of map keys ('/' on the parameter server).
    const std::size_t colon = from_xmlrpc.find(": ");
    std::string key = from_xmlrpc.substr(0, colon);
    for (char& c : key)
      c = c == '/' ? '.' : c;
    EXPECT_EQ(key + from_xmlrpc.substr(colon), from_json);
  }
}

}  // namespace physics_mapper
