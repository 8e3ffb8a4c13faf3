#include "physics_mapper/core/interaction_graph.h"

#include <map>
#include <numeric>

namespace physics_mapper
{
namespace core
{
namespace
{
int find(std::vector<int>& parent, int i)
{
  while (parent[i] != i)
  {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void unite(std::vector<int>& parent, int a, int b)
{
  a = find(parent, a);
  b = find(parent, b);
  if (a != b)
    parent[std::max(a, b)] = std::min(a, b);
}
}  // namespace

std::vector<std::vector<int>> InteractionGraph::groups(int n, std::vector<int>& parent)
{
  std::map<int, std::vector<int>> by_root;
  for (int i = 0; i < n; ++i)
    by_root[find(parent, i)].push_back(i);
  std::vector<std::vector<int>> out;
  for (auto& entry : by_root)  // roots are the smallest index of their group: sorted order
    out.push_back(entry.second);
  return out;
}

std::vector<std::vector<int>> InteractionGraph::clusters(const Scene& scene, double margin)
{
  const int n = static_cast<int>(scene.objects.size());
  std::vector<std::vector<BoundingBox>> boxes(n);
  std::vector<BoundingBox> hull(n);
  for (int i = 0; i < n; ++i)
    for (const Hypothesis& h : scene.objects[i].hypotheses)
    {
      boxes[i].push_back(BoundingBox::of(scene.objects[i].model, h.pose).inflated(margin));
      hull[i].extend(boxes[i].back());
    }
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
    {
      if (find(parent, i) == find(parent, j) || !hull[i].overlaps(hull[j]))
        continue;
      bool linked = false;
      for (std::size_t a = 0; a < boxes[i].size() && !linked; ++a)
        for (std::size_t b = 0; b < boxes[j].size() && !linked; ++b)
          linked = boxes[i][a].overlaps(boxes[j][b]);
      if (linked)
        unite(parent, i, j);
    }
  return groups(n, parent);
}

std::vector<std::vector<int>> InteractionGraph::components(const std::vector<BoundingBox>& boxes, double margin)
{
  const int n = static_cast<int>(boxes.size());
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (boxes[i].inflated(margin).overlaps(boxes[j].inflated(margin)))
        unite(parent, i, j);
  return groups(n, parent);
}

}  // namespace core
}  // namespace physics_mapper
