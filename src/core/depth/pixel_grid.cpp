#include "physics_mapper/core/depth/pixel_grid.h"

#include <algorithm>

namespace physics_mapper
{
namespace core
{
CellRect CellRect::unite(const CellRect& other) const
{
  if (other.empty())
    return *this;
  if (empty())
    return other;
  CellRect r;
  r.i0 = std::min(i0, other.i0);
  r.j0 = std::min(j0, other.j0);
  r.columns = std::max(i0 + columns, other.i0 + other.columns) - r.i0;
  r.rows = std::max(j0 + rows, other.j0 + other.rows) - r.j0;
  return r;
}

}  // namespace core
}  // namespace physics_mapper
