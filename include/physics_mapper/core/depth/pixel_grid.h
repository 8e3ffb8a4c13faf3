/**
 * @file pixel_grid.h
 * @brief A rectangle of image pixels sampled every `stride` pixels (the region of interest).
 */
#pragma once

#include <cstddef>

namespace physics_mapper
{
namespace core
{
/**
 * @brief Cell (i, j), 0 <= i < columns, 0 <= j < rows, samples pixel (u0 + i stride,
 * v0 + j stride). Cells are stored row-major. An empty grid has no cell.
 */
struct PixelGrid
{
  int u0 = 0;
  int v0 = 0;
  int columns = 0;
  int rows = 0;
  int stride = 1;

  std::size_t size() const
  {
    return static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows);
  }
  bool empty() const
  {
    return columns <= 0 || rows <= 0;
  }
  int u(int i) const
  {
    return u0 + i * stride;
  }
  int v(int j) const
  {
    return v0 + j * stride;
  }
};

/** @brief Cells [i0, i0 + columns) x [j0, j0 + rows) of a PixelGrid. */
struct CellRect
{
  int i0 = 0;
  int j0 = 0;
  int columns = 0;
  int rows = 0;

  bool empty() const
  {
    return columns <= 0 || rows <= 0;
  }
  bool contains(int i, int j) const
  {
    return i >= i0 && i < i0 + columns && j >= j0 && j < j0 + rows;
  }
  std::size_t size() const
  {
    return empty() ? 0 : static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows);
  }
  /** @brief The smallest rectangle holding both (an empty one is ignored). */
  CellRect unite(const CellRect& other) const;
};

}  // namespace core
}  // namespace physics_mapper
