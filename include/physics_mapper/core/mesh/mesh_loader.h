/**
 * @file mesh_loader.h
 * @brief Mesh files and triangle lists to convex parts (ROS-free; assimp and qhull).
 */
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "physics_mapper/core/geometry/pose.h"
#include "physics_mapper/core/geometry/primitive.h"

namespace physics_mapper
{
namespace mesh
{
/** @brief A bad mesh: `field` says where ("resource", "scale", "parts[2]", ...). */
class MeshError : public std::runtime_error
{
 public:
  MeshError(const std::string& field, const std::string& problem)
      : std::runtime_error(field + " " + problem), field_(field), problem_(problem)
  {
  }
  const std::string& field() const
  {
    return field_;
  }
  const std::string& problem() const
  {
    return problem_;
  }

 private:
  std::string field_;
  std::string problem_;
};

/** @brief One part of a mesh: its own vertices and triangles (indices into `vertices`). */
struct MeshPart
{
  std::string name;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  /** Optional: index of each vertex in the mesh this part was split from (for messages). */
  std::vector<int> source_index;
};

/**
 * @brief Reads meshes and turns each part into one convex primitive (its convex hull).
 *
 * Parts: every node of the file with meshes is one part (an OBJ object or group, a DAE node),
 * with the node's transforms applied; STL and PLY files, which have no structure, are split
 * into connected components (connectedComponents()). A non-convex object is the union of
 * its convex parts: decompose it first (scripts/convex_decompose.py).
 *
 * Model files are untrusted: before assimp reads one, what its header or structure claims is
 * checked against its size and the limits (MeshFileCheck), and between assimp's import and its
 * post-processing every face is checked to have vertices, all in range.
 */
class MeshLoader
{
 public:
  static constexpr std::int64_t kMaxFileBytes = 64 * 1024 * 1024;
  /**
   * Vertices within this fraction of a mesh's largest bounding-box extent of each other, in
   * every coordinate, are one point when it is split into parts (PositionWeld says exactly
   * which): 1e-7 m for a 10 cm object, about 8 float32 rounding steps at the scale of the
   * extent, and core::InputCheck::kMinSize for a 100 m one.
   */
  static constexpr double kJoinTolerance = 1e-6;

  /** @brief Lower-case extensions read: stl (binary and ASCII), obj, ply, dae. */
  static const std::vector<std::string>& supportedExtensions();

  /**
   * @brief The local path of a `file://` URI (or an absolute path as is).
   * @throws MeshError("resource") for another scheme or a relative path
   */
  static std::string localPath(const std::string& uri);

  /**
   * @brief Reads a mesh file.
   * @throws MeshError("resource") if missing, unreadable, too large, of an unsupported format,
   *   claiming more than it holds or more than the limits (MeshFileCheck), with a face without
   *   vertices or with a vertex index out of range, or without triangles; MeshError("parts...")
   *   for too many parts or vertices
   */
  static std::vector<MeshPart> loadFile(const std::string& path);

  /** @brief Reads a mesh from memory; `name` (with extension) gives the format. */
  static std::vector<MeshPart> loadMemory(const std::vector<std::uint8_t>& data, const std::string& name);

  /**
   * @brief Splits triangles into connected components, as for STL: triangles whose corners are
   * at one position (within kJoinTolerance of the mesh's extent, PositionWeld) are connected,
   * whatever their vertex indices, so that a file with a vertex per face corner (STL with facet
   * normals) splits as one with shared vertices. Each part keeps one vertex per position, the
   * lowest-indexed, and names it by that index in `source_index`.
   */
  static std::vector<MeshPart> connectedComponents(const MeshPart& mesh);

  /**
   * @brief One convex primitive per part: the hull of its vertices scaled by `scale`, placed at
   * `pose`, remembering `resource` for display (empty for inline meshes, whose triangles are
   * kept on the hull for display instead).
   * @throws MeshError("scale") unless every factor is finite and > 0; MeshError("parts[k]...")
   *   for a part with non-finite or absurd vertices (beyond core::InputCheck::kMaxSize), a flat
   *   hull or one thinner than core::InputCheck::kMinSize, or more than
   *   core::InputCheck::kMaxHullVertices hull vertices (refused as qhull returns the hull)
   */
  static std::vector<core::Primitive> convexParts(const std::vector<MeshPart>& parts, const Eigen::Vector3d& scale,
                                                  const core::Pose& pose, const std::string& resource);
};

}  // namespace mesh
}  // namespace physics_mapper
