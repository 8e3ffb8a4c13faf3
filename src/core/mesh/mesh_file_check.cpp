#include "physics_mapper/core/mesh/internal/mesh_file_check.h"

#include <cstdint>
#include <cstring>

#include "physics_mapper/core/mesh/internal/dae_node_graph.h"
#include "physics_mapper/core/mesh/internal/ply_header.h"
#include "physics_mapper/core/mesh/mesh_loader.h"
#include "physics_mapper/core/model/input_check.h"

namespace physics_mapper
{
namespace mesh
{
namespace
{
using core::InputCheck;

constexpr std::size_t kStlHeaderBytes = 84;  // 80 bytes of text, then the uint32 triangle count
constexpr std::size_t kStlTriangleBytes = 50;

bool isSpace(char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

/** @brief assimp's test for a binary STL: the size its count gives, in uint32 arithmetic. */
bool isBinaryStl(const std::string& data, std::uint32_t* count)
{
  if (data.size() < kStlHeaderBytes)
    return false;
  std::memcpy(count, data.data() + 80, sizeof(*count));
  return static_cast<std::uint32_t>(*count * kStlTriangleBytes + kStlHeaderBytes) ==
         static_cast<std::uint32_t>(data.size());
}

/** @brief The `vertex` keywords (followed by white space) of an ASCII STL, as assimp reads them. */
std::size_t asciiStlVertices(const std::string& data)
{
  std::size_t count = 0;
  for (std::size_t at = data.find("vertex"); at != std::string::npos; at = data.find("vertex", at + 6))
    if (at + 6 < data.size() && isSpace(data[at + 6]))
      ++count;
  return count;
}

std::string tooManyVertices(const std::string& name, std::size_t vertices, const std::string& how)
{
  return "'" + name + "' has " + std::to_string(vertices) + " vertices" + how + ", more than " +
         std::to_string(InputCheck::kMaxMeshVertices) + " (decimate it)";
}
}  // namespace

constexpr int MeshFileCheck::kMaxObjStatements;

void MeshFileCheck::check(const std::string& data, const std::string& extension, const std::string& name)
{
  if (extension == "stl")
    checkStl(data, name);
  else if (extension == "obj")
    checkObj(data, name);
  else if (extension == "ply")
    PlyHeader::parse(data).check(data.size(), name);
  else if (extension == "dae")
    DaeNodeGraph::scan(data).check(name);
}

void MeshFileCheck::checkStl(const std::string& data, const std::string& name)
{
  std::uint32_t count = 0;
  if (isBinaryStl(data, &count))
  {
    const std::uint64_t needed = kStlHeaderBytes + static_cast<std::uint64_t>(count) * kStlTriangleBytes;
    if (needed != data.size())
      throw MeshError("resource", "'" + name + "' claims " + std::to_string(count) + " triangles (" +
                                      std::to_string(needed) + " bytes), but has " + std::to_string(data.size()) +
                                      " bytes");
    if (3 * static_cast<std::uint64_t>(count) > static_cast<std::uint64_t>(InputCheck::kMaxMeshVertices))
      throw MeshError("resource", tooManyVertices(name, 3 * static_cast<std::size_t>(count),
                                                  " (" + std::to_string(count) + " triangles of 3)"));
    return;
  }
  const std::size_t vertices = asciiStlVertices(data);
  if (vertices > static_cast<std::size_t>(InputCheck::kMaxMeshVertices))
    throw MeshError("resource", tooManyVertices(name, vertices, " (`vertex` lines)"));
}

void MeshFileCheck::checkObj(const std::string& data, const std::string& name)
{
  std::size_t statements = 0;
  for (std::size_t line = 0; line < data.size(); ++line)
  {
    while (line < data.size() && (data[line] == ' ' || data[line] == '\t'))
      ++line;
    const bool statement = line + 1 < data.size() && (data[line] == 'o' || data[line] == 'g') &&
                           (data[line + 1] == ' ' || data[line + 1] == '\t');
    if (statement && ++statements > static_cast<std::size_t>(kMaxObjStatements))
      throw MeshError("resource", "'" + name + "' has more than " + std::to_string(kMaxObjStatements) +
                                      " `o` and `g` statements (objects and groups); an object has at most " +
                                      std::to_string(InputCheck::kMaxPrimitivesPerObject) + " parts");
    line = data.find('\n', line);
    if (line == std::string::npos)
      break;
  }
}

}  // namespace mesh
}  // namespace physics_mapper
