/**
 * @file mesh_file_check_test.cpp
 * @brief Untrusted model files: each file that crashed assimp, exhausted memory or took minutes
 * is written here and must be refused by MeshLoader quickly, with an error on `resource` saying
 * what the file claims. Each load runs in a child limited to 1 GB and 20 s (test::runLimited),
 * so that the code before the checks fails these tests instead of the machine.
 */
#include "physics_mapper/core/mesh/internal/mesh_file_check.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>

#include "limited_run.h"
#include "mesh_file_test.h"
#include "physics_mapper/core/mesh/internal/dae_node_graph.h"
#include "physics_mapper/core/mesh/mesh_loader.h"
#include "physics_mapper/core/model/input_check.h"

namespace physics_mapper
{
namespace mesh
{
namespace
{
/** A DAE whose one geometry is a tetrahedron; `library` and `scene` are node elements. */
std::string dae(const std::string& library, const std::string& scene)
{
  return "<?xml version=\"1.0\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "<asset><unit meter=\"1\"/><up_axis>Z_UP</up_axis></asset>\n"
         "<library_geometries><geometry id=\"g\"><mesh><source id=\"p\">"
         "<float_array id=\"pa\" count=\"12\">0 0 0 0.1 0 0 0 0.1 0 0 0 0.1</float_array><technique_common>"
         "<accessor source=\"#pa\" count=\"4\" stride=\"3\"><param name=\"X\" type=\"float\"/>"
         "<param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common></source>"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices><triangles count=\"4\">"
         "<input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>"
         "</mesh></geometry></library_geometries>\n" +
         (library.empty() ? std::string() : "<library_nodes>" + library + "</library_nodes>\n") +
         "<library_visual_scenes><visual_scene id=\"s\">" + scene +
         "</visual_scene></library_visual_scenes>\n<scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>\n";
}

std::string asciiPly(int vertices, const std::string& faces)
{
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\nelement vertex " << vertices
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << std::count(faces.begin(), faces.end(), '\n')
      << "\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n"
      << faces;
  return out.str();
}

class MeshFileCheckTest : public MeshFileTest
{
 protected:
  /** Expects loading `path` to end, in the limits, with an error on `resource` saying `words`. */
  void expectRefused(const std::string& path, const std::string& words)
  {
    const test::LimitedRun run = test::runLimited(
        [&path]
        {
          try
          {
            MeshLoader::loadFile(path);
            return std::string("no error");
          }
          catch (const MeshError& error)
          {
            return error.field() + ": " + error.what();
          }
        });
    EXPECT_TRUE(run.finished) << path << ": the load ended with " << run.how << " after " << run.seconds << " s";
    EXPECT_EQ(run.text.compare(0, 10, "resource: "), 0) << run.text;
    EXPECT_NE(run.text.find(words), std::string::npos) << run.text;
  }
};
}  // namespace

TEST_F(MeshFileCheckTest, DaeWithACycleOfInstanceNodesIsRefused)
{
  // assimp recursed until the stack overflowed (SIGSEGV).
  const std::string cycle =
      dae("<node id=\"a\"><instance_node url=\"#b\"/></node>"
          "<node id=\"b\"><instance_geometry url=\"#g\"/><instance_node url=\"#a\"/></node>",
          "<node id=\"root\"><instance_node url=\"#a\"/></node>");
  expectRefused(write("cycle.dae", cycle), "cycle of instance_node references: 'a' -> 'b' -> 'a'");
  // The same through a node's own name, and through an entity-encoded url.
  expectRefused(write("self.dae", dae("", "<node id=\"n\" name=\"n\"><instance_node url=\"&#35;n\"/></node>")),
                "cycle");
}

TEST_F(MeshFileCheckTest, DaeNestedDeeperThanTheLimitIsRefused)
{
  // 20,000 nested nodes overflowed assimp's stack.
  const int levels = 20000;
  std::string nested;
  for (int k = 0; k < levels; ++k)
    nested += "<node>";
  nested += "<instance_geometry url=\"#g\"/>";
  for (int k = 0; k < levels; ++k)
    nested += "</node>";
  expectRefused(write("deep.dae", dae("", nested)), "nested 20001 levels deep, more than 256");
  // A chain of library nodes, each instancing the next: deep once expanded, shallow as written.
  std::string chain;
  for (int k = 0; k < 300; ++k)
    chain += "<node id=\"n" + std::to_string(k) + "\"><instance_node url=\"#n" + std::to_string(k + 1) + "\"/></node>";
  chain += "<node id=\"n300\"><instance_geometry url=\"#g\"/></node>";
  expectRefused(write("chain.dae", dae(chain, "<node><instance_node url=\"#n0\"/></node>")),
                "levels deep once instance_node references are expanded, more than 256");
}

TEST_F(MeshFileCheckTest, DaeWhoseNodesExpandToBillionsIsRefused)
{
  // 30 library nodes each instancing the next twice: 2^30 leaves from 3 kB (past 6 GB in seconds).
  std::string library;
  for (int k = 0; k < 30; ++k)
    library += "<node id=\"n" + std::to_string(k) + "\"><instance_node url=\"#n" + std::to_string(k + 1) +
               "\"/><instance_node url=\"#n" + std::to_string(k + 1) + "\"/></node>";
  library += "<node id=\"n30\"><instance_geometry url=\"#g\"/></node>";
  const std::string file = dae(library, "<node><instance_node url=\"#n0\"/></node>");
  ASSERT_LT(file.size(), 4000u);
  expectRefused(write("bomb.dae", file), "2147483649 scene nodes once instance_node references are expanded");
}

TEST_F(MeshFileCheckTest, PlyHeaderClaimingMoreThanTheFileHoldsIsRefused)
{
  // 189 bytes claiming 10^9 vertices: assimp allocated them (past 6 GB).
  const std::string ascii = asciiPly(1000000000, "3 0 1 2\n");
  expectRefused(write("claims.ply", ascii), "claims 1000000000 'vertex' elements of at least 6 bytes");
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 500000000\nproperty list uchar int vertex_indices\nend_header\n";
  binary += std::string(4 * 12 + 13, '\0');
  expectRefused(write("faces.ply", binary), "claims 500000000 'face' elements of at least 1 bytes");
}

TEST_F(MeshFileCheckTest, PlyFacesWithoutVerticesOrOutOfRangeAreRefused)
{
  // A face without vertices tripped an assertion of assimp's triangulation (abort); an index out
  // of range made its post-processing read out of bounds (SIGSEGV).
  expectRefused(write("empty_face.ply", asciiPly(4, "3 0 2 1\n0\n")), "face without vertices (mesh 0, face 1)");
  expectRefused(write("far_index.ply", asciiPly(4, "3 0 2 1\n3 0 1 1000000\n")),
                "vertex index 1000000, out of range (4 vertices)");
}

TEST_F(MeshFileCheckTest, BinaryStlWithMoreTrianglesThanTheVertexLimitIsRefused)
{
  // 63 MB of random triangles peaked at 2.6 GB before the vertex limit refused them.
  const std::uint32_t count = 1260000;
  std::string data(80, ' ');
  data.append(reinterpret_cast<const char*>(&count), 4);
  data.reserve(84 + 50 * static_cast<std::size_t>(count));
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coordinate(-0.1f, 0.1f);
  for (std::uint32_t t = 0; t < count; ++t)
  {
    float values[12] = {0, 0, 1};
    for (int k = 3; k < 12; ++k)
      values[k] = coordinate(rng);
    data.append(reinterpret_cast<const char*>(values), sizeof(values));
    data.append(2, '\0');
  }
  expectRefused(write("random.stl", data), "3780000 vertices (1260000 triangles of 3), more than 1000000");
  // 88 bytes whose count makes assimp's uint32 size test wrap (85899346 x 50 + 84 = 2^32 + 88).
  std::string wrapped(80, ' ');
  const std::uint32_t wrapping = 85899346;
  wrapped.append(reinterpret_cast<const char*>(&wrapping), 4);
  wrapped.append(4, '\0');
  expectRefused(write("wrapped.stl", wrapped), "claims 85899346 triangles (4294967384 bytes), but has 88 bytes");
}

TEST_F(MeshFileCheckTest, AsciiStlWithMoreVertexLinesThanTheLimitIsRefused)
{
  std::string data = "solid big\n";
  const std::string facet =
      "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  for (int t = 0; t <= core::InputCheck::kMaxMeshVertices / 3; ++t)
    data += facet;
  data += "endsolid big\n";
  expectRefused(write("big_ascii.stl", data), "1000002 vertices (`vertex` lines), more than 1000000");
}

TEST_F(MeshFileCheckTest, ObjWithTooManyObjectsIsRefusedAtOnce)
{
  // 10^5 `o` objects took assimp 175 s (it looks every name up among the objects).
  std::string data = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\n";
  for (int k = 0; k < 100000; ++k)
    data += "o part" + std::to_string(k) + "\nf 1 2 3\n";
  expectRefused(write("objects.obj", data), "more than 4096 `o` and `g` statements");
}

TEST_F(MeshFileCheckTest, CheckedFilesLoadAsBefore)
{
  // Honest files at the limits pass the checks: a diamond of instances (a DAG, no cycle), a
  // binary PLY whose data is exactly what its header claims, an OBJ of 300 statements.
  const std::string diamond = dae(
      "<node id=\"leaf\"><instance_geometry url=\"#g\"/></node>"
      "<node id=\"left\"><instance_node url=\"#leaf\"/></node><node id=\"right\"><instance_node url=\"#leaf\"/></node>",
      "<node id=\"top\"><instance_node url=\"#left\"/><instance_node url=\"#right\"/></node>");
  EXPECT_EQ(MeshLoader::loadFile(write("diamond.dae", diamond)).size(), 2u) << "one part per instance of the leaf";
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const float corners[12] = {0, 0, 0, 0.1f, 0, 0, 0, 0.1f, 0, 0, 0, 0.1f};
  binary.append(reinterpret_cast<const char*>(corners), sizeof(corners));
  const std::int32_t faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& face : faces)
  {
    binary.push_back(3);
    binary.append(reinterpret_cast<const char*>(face), sizeof(face));
  }
  EXPECT_EQ(MeshLoader::loadFile(write("tetra.ply", binary)).size(), 1u);
  std::string obj = "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\n";
  for (int k = 0; k < 300; ++k)
    obj += "g same\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  EXPECT_EQ(MeshLoader::loadFile(write("groups.obj", obj)).size(), 1u) << "one group, named 300 times";
}

TEST_F(MeshFileCheckTest, FilesInMemoryAreCheckedToo)
{
  const test::LimitedRun run = test::runLimited(
      []
      {
        const std::string cycle = dae("", "<node id=\"n\"><instance_node url=\"#n\"/></node>");
        try
        {
          MeshLoader::loadMemory(std::vector<std::uint8_t>(cycle.begin(), cycle.end()), "model.dae");
          return std::string("no error");
        }
        catch (const MeshError& error)
        {
          return error.field() + ": " + error.what();
        }
      });
  EXPECT_TRUE(run.finished) << "the load ended with " << run.how;
  EXPECT_EQ(run.text, "resource: resource 'model.dae' has a cycle of instance_node references: 'n' -> 'n'");
}

}  // namespace mesh
}  // namespace physics_mapper
