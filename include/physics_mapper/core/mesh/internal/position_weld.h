/**
 * @file position_weld.h
 * @brief Vertices that are one point: within a tolerance of each other in every coordinate.
 *
 * Internal to the mesh library (MeshLoader::connectedComponents uses it).
 */
#pragma once

#include <Eigen/Core>
#include <vector>

namespace physics_mapper
{
namespace mesh
{
/** @brief Groups vertices by position, whatever their indices (or their normals in the file). */
class PositionWeld
{
 public:
  /**
   * @brief For every vertex, the lowest index of the vertices joined with it.
   *
   * With t = `relative_tolerance` times the largest extent of the finite vertices' bounding
   * box, vertices are joined when they fall in the same or in neighbouring cells of a grid of
   * side t (from the box's low corner): every two vertices within t of each other in every
   * coordinate are joined, none more than 2 t apart in some coordinate directly; joins are
   * transitive. A non-finite vertex is joined with none. When t is 0 (all finite vertices equal)
   * or not finite, or the grid would have more than 2^21 cells per axis, only equal positions
   * are joined. Expected time linear in the number of vertices (a hash of occupied cells).
   */
  static std::vector<int> representatives(const std::vector<Eigen::Vector3d>& vertices, double relative_tolerance);
};

}  // namespace mesh
}  // namespace physics_mapper
