#include "physics_mapper/core/mesh/internal/position_weld.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <unordered_map>

namespace physics_mapper
{
namespace mesh
{
namespace
{
/** @brief Union-find whose root is the lowest index of its set. */
class LowestRoot
{
 public:
  explicit LowestRoot(std::size_t size) : root_(size)
  {
    std::iota(root_.begin(), root_.end(), 0);
  }
  int find(int v)
  {
    while (root_[v] != v)
      v = root_[v] = root_[root_[v]];
    return v;
  }
  void join(int a, int b)
  {
    a = find(a);
    b = find(b);
    if (a != b)
      root_[std::max(a, b)] = std::min(a, b);
  }
  std::vector<int> roots()
  {
    std::vector<int> out(root_.size());
    for (std::size_t v = 0; v < root_.size(); ++v)
      out[v] = find(static_cast<int>(v));
    return out;
  }

 private:
  std::vector<int> root_;
};

constexpr int kCellBits = 21;  // cells per axis below 2^21: a tolerance of at least 1e-6 of the extent

std::uint64_t cellKey(const std::array<std::int64_t, 3>& cell)
{
  return (static_cast<std::uint64_t>(cell[0]) << (2 * kCellBits)) | (static_cast<std::uint64_t>(cell[1]) << kCellBits) |
         static_cast<std::uint64_t>(cell[2]);
}

void joinEqual(const std::vector<Eigen::Vector3d>& vertices, LowestRoot* sets)
{
  std::map<std::array<double, 3>, int> first;
  for (std::size_t v = 0; v < vertices.size(); ++v)
    if (vertices[v].allFinite())
    {
      const auto found =
          first.emplace(std::array<double, 3>{vertices[v].x(), vertices[v].y(), vertices[v].z()}, static_cast<int>(v));
      sets->join(found.first->second, static_cast<int>(v));
    }
}

/** @brief Joins the first vertex of every occupied cell with those of its 26 neighbours. */
void joinNeighbours(const std::unordered_map<std::uint64_t, int>& first, LowestRoot* sets)
{
  const std::uint64_t mask = (std::uint64_t{1} << kCellBits) - 1;
  for (const auto& entry : first)
  {
    const std::array<std::int64_t, 3> cell = {static_cast<std::int64_t>(entry.first >> (2 * kCellBits)),
                                              static_cast<std::int64_t>((entry.first >> kCellBits) & mask),
                                              static_cast<std::int64_t>(entry.first & mask)};
    // The 13 neighbours after this cell in lexicographic order of offsets; the others see it.
    for (int dx = 0; dx <= 1; ++dx)
      for (int dy = dx == 0 ? 0 : -1; dy <= 1; ++dy)
        for (int dz = (dx == 0 && dy == 0) ? 1 : -1; dz <= 1; ++dz)
        {
          const std::array<std::int64_t, 3> other = {cell[0] + dx, cell[1] + dy, cell[2] + dz};
          if (other[1] < 0 || other[2] < 0 || other[0] > static_cast<std::int64_t>(mask) ||
              other[1] > static_cast<std::int64_t>(mask) || other[2] > static_cast<std::int64_t>(mask))
            continue;
          const auto found = first.find(cellKey(other));
          if (found != first.end())
            sets->join(entry.second, found->second);
        }
  }
}
}  // namespace

std::vector<int> PositionWeld::representatives(const std::vector<Eigen::Vector3d>& vertices, double relative_tolerance)
{
  LowestRoot sets(vertices.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const Eigen::Vector3d& v : vertices)
    if (v.allFinite())
    {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  const double extent = (hi - lo).maxCoeff();
  const double tolerance = relative_tolerance * extent;
  if (!(tolerance > 0.0) || !std::isfinite(tolerance) || extent / tolerance >= (1 << kCellBits) - 2)
  {
    joinEqual(vertices, &sets);
    return sets.roots();
  }
  std::unordered_map<std::uint64_t, int> first;  // occupied cell -> its lowest vertex
  first.reserve(vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v)
  {
    if (!vertices[v].allFinite())
      continue;
    const Eigen::Vector3d scaled = (vertices[v] - lo) / tolerance;
    const std::array<std::int64_t, 3> cell = {static_cast<std::int64_t>(std::floor(scaled.x())),
                                              static_cast<std::int64_t>(std::floor(scaled.y())),
                                              static_cast<std::int64_t>(std::floor(scaled.z()))};
    const auto found = first.emplace(cellKey(cell), static_cast<int>(v));
    sets.join(found.first->second, static_cast<int>(v));
  }
  joinNeighbours(first, &sets);
  return sets.roots();
}

}  // namespace mesh
}  // namespace physics_mapper
