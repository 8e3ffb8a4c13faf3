#include "physics_mapper/core/depth/depth_layers.h"

#include <algorithm>
#include <limits>

#include "physics_mapper/core/common/input_error.h"

namespace physics_mapper
{
namespace core
{
DepthLayers::DepthLayers(const Scene& scene, const DepthCamera& camera, int stride) : renderer_(camera)
{
  if (stride < 1)
    throw InputError("", -1, "depth stride", "is " + std::to_string(stride) + ", must be >= 1");
  // Region of interest: the union of every hypothesis's projected bounding ball.
  const PixelGrid full = renderer_.fullGrid(1);
  CellRect roi;
  std::vector<std::vector<CellRect>> bounds(scene.objects.size());
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
  {
    const SceneObject& o = scene.objects[k];
    const double radius = o.model.boundingRadius();
    for (const Hypothesis& h : o.hypotheses)
    {
      bounds[k].push_back(renderer_.project(h.pose.position, radius, full));
      roi = roi.unite(bounds[k].back());
    }
  }
  grid_.stride = stride;
  grid_.u0 = roi.i0;
  grid_.v0 = roi.j0;
  grid_.columns = roi.empty() ? 0 : (roi.columns + stride - 1) / stride;
  grid_.rows = roi.empty() ? 0 : (roi.rows + stride - 1) / stride;
  background_.assign(grid_.size(), std::numeric_limits<float>::infinity());
  if (!grid_.empty())
    renderer_.renderStatic(scene.static_world, grid_, background_.data());

  layers_.resize(scene.objects.size());
  for (std::size_t k = 0; k < scene.objects.size(); ++k)
  {
    const SceneObject& o = scene.objects[k];
    ids_.push_back(o.id);
    models_.push_back(renderer_.addModel(o.model.primitives));
    const double radius = o.model.boundingRadius();
    for (const Hypothesis& h : o.hypotheses)
    {
      DepthLayer layer;
      layer.cells = renderer_.project(h.pose.position, radius, grid_);
      layer.depth.resize(layer.cells.size());
      if (!layer.cells.empty())
        renderer_.render(models_.back(), h.pose, grid_, layer.cells, layer.depth.data());
      layers_[k].push_back(std::move(layer));
    }
  }
}

int DepthLayers::objectIndex(const std::string& id) const
{
  const auto it = std::find(ids_.begin(), ids_.end(), id);
  return it == ids_.end() ? -1 : static_cast<int>(it - ids_.begin());
}

std::vector<float> DepthLayers::compose(const std::vector<int>& objects, const std::vector<int>& hypotheses) const
{
  std::vector<float> out = background_;
  for (std::size_t m = 0; m < objects.size(); ++m)
  {
    const DepthLayer& l = layers_[objects[m]][hypotheses[m]];
    for (int j = 0; j < l.cells.rows; ++j)
    {
      float* row = out.data() + static_cast<std::size_t>(l.cells.j0 + j) * grid_.columns + l.cells.i0;
      const float* src = l.depth.data() + static_cast<std::size_t>(j) * l.cells.columns;
      for (int i = 0; i < l.cells.columns; ++i)
        row[i] = std::min(row[i], src[i]);
    }
  }
  return out;
}

}  // namespace core
}  // namespace physics_mapper
