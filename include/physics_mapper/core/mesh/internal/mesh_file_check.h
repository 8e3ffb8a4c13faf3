/**
 * @file mesh_file_check.h
 * @brief Checks a model file's bytes before assimp reads them: model files are untrusted.
 *
 * Internal to the mesh library (MeshLoader calls it).
 */
#pragma once

#include <string>

namespace physics_mapper
{
namespace mesh
{
/**
 * @brief Refuses, from the bytes alone and in time about linear in their number (n log n), a
 * file that would make assimp allocate beyond what the file holds, recurse without bound, or
 * spend time quadratic in its size: what each format's header or structure claims is checked
 * against the file's size and against the mesh limits (core::InputCheck) before assimp
 * allocates it.
 *
 * Per format: a binary STL's triangle count against the file size, and 3 vertices per
 * triangle (as the file stores them) against core::InputCheck::kMaxMeshVertices, as an ASCII
 * STL's `vertex` lines; a PLY's header (PlyHeader::check); an OBJ's `o` and `g` statements
 * against kMaxObjStatements; a DAE's node graph (DaeNodeGraph::check).
 */
class MeshFileCheck
{
 public:
  /**
   * `o` and `g` statements in an OBJ. Each creates or selects an object, and assimp looks an
   * `o` name up linearly among the objects: time quadratic in their number (docs/design.md).
   * An object model has at most core::InputCheck::kMaxPrimitivesPerObject parts.
   */
  static constexpr int kMaxObjStatements = 4096;

  /**
   * @brief Checks `data`, the whole file, in the format of `extension` (lower case: stl,
   * obj, ply or dae); `name` is the file's name in messages.
   * @throws MeshError("resource") naming the file, what it claims and the bound it breaks
   */
  static void check(const std::string& data, const std::string& extension, const std::string& name);

 private:
  static void checkStl(const std::string& data, const std::string& name);
  static void checkObj(const std::string& data, const std::string& name);
};

}  // namespace mesh
}  // namespace physics_mapper
