/**
 * @file dae_node_graph_test.cpp
 * @brief DaeNodeGraph: the node graph as assimp's COLLADA loader resolves it.
 */
#include "physics_mapper/core/mesh/internal/dae_node_graph.h"

#include <gtest/gtest.h>

#include "physics_mapper/core/mesh/mesh_loader.h"

namespace physics_mapper
{
namespace mesh
{
namespace
{
std::string collada(const std::string& library, const std::string& scene)
{
  return "<?xml version=\"1.0\"?><COLLADA><library_nodes>" + library +
         "</library_nodes><library_visual_scenes><visual_scene id=\"s\">" + scene +
         "</visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>";
}
}  // namespace

TEST(DaeNodeGraphTest, InstancesResolveInTheLibraryFirstThenInTheSceneByName)
{
  // "#x" is the library's x, not the scene node named x that instances it: no cycle.
  const std::string text =
      collada("<node id=\"x\"><node/></node>",
              "<node name=\"x\"><instance_node url=\"#x\"/></node>"
              "<node id=\"y\"/><node><instance_node url=\"#y\"/><instance_node url=\"#none\"/></node>");
  const DaeNodeGraph graph = DaeNodeGraph::scan(text);
  EXPECT_NO_THROW(graph.check("a.dae"));
  // s, x (with x and its child), y, the last node (y again and one unresolved reference).
  EXPECT_EQ(graph.expandedNodes(), 1 + 3 + 1 + 3);
  EXPECT_EQ(graph.nestingDepth(), 2);
}

TEST(DaeNodeGraphTest, ReadsTheXmlAsPugixmlDoes)
{
  // Comments, CDATA and declarations hold no nodes; attribute values are decoded; a quoted '>'
  // does not end a tag; elements outside the scene structure are not nodes.
  const std::string text =
      "<?xml version=\"1.0\"?><!DOCTYPE c [<!ENTITY e \"<node>\">]><COLLADA>"
      "<!-- <node id=\"c\"><instance_node url=\"#c\"/></node> -->"
      "<library_nodes><node id=\"a&amp;b\" name='a > b'><![CDATA[<node>]]><instance_node url=\"&#x23;a&amp;b\"/>"
      "</node></library_nodes><extra><node id=\"z\"><instance_node url=\"#z\"/></node></extra>"
      "<library_visual_scenes><visual_scene id=\"s\"><node/></visual_scene></library_visual_scenes>"
      "<scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>";
  const DaeNodeGraph graph = DaeNodeGraph::scan(text);
  EXPECT_EQ(graph.nestingDepth(), 2);
  EXPECT_EQ(graph.expandedNodes(), 2) << "the library's cycle is not in the scene";
  EXPECT_NO_THROW(graph.check("b.dae")) << "a cycle the scene never reaches is not expanded by assimp";
  const std::string reached = collada("<node id=\"a&amp;b\"><instance_node url=\"&#x23;a&amp;b\"/></node>",
                                      "<node><instance_node url=\"#a&amp;b\"/></node>");
  try
  {
    DaeNodeGraph::scan(reached).check("c.dae");
    FAIL() << "a reached cycle must be refused";
  }
  catch (const MeshError& error)
  {
    EXPECT_NE(std::string(error.what()).find("cycle of instance_node references: 'a&b' -> 'a&b'"), std::string::npos)
        << error.what();
  }
}

TEST(DaeNodeGraphTest, LimitsAreInclusive)
{
  // 256 levels (the visual scene and 255 nested nodes) and 10,000 nodes pass; one more does not.
  std::string nested;
  for (int k = 0; k < DaeNodeGraph::kMaxDepth - 1; ++k)
    nested += "<node>";
  for (int k = 0; k < DaeNodeGraph::kMaxDepth - 1; ++k)
    nested += "</node>";
  EXPECT_NO_THROW(DaeNodeGraph::scan(collada("", nested)).check("d.dae"));
  EXPECT_THROW(DaeNodeGraph::scan(collada("", "<node>" + nested + "</node>")).check("d.dae"), MeshError);
  std::string wide;
  for (int k = 0; k < DaeNodeGraph::kMaxNodes - 1; ++k)
    wide += "<node/>";
  EXPECT_EQ(DaeNodeGraph::scan(collada("", wide)).expandedNodes(), DaeNodeGraph::kMaxNodes);
  EXPECT_NO_THROW(DaeNodeGraph::scan(collada("", wide)).check("w.dae"));
  EXPECT_THROW(DaeNodeGraph::scan(collada("", wide + "<node/>")).check("w.dae"), MeshError);
}

}  // namespace mesh
}  // namespace physics_mapper
