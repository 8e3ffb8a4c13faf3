#include "physics_mapper/core/search/internal/interaction_graph.h"

#include <algorithm>
#include <map>
#include <numeric>

namespace physics_mapper
{
namespace core
{
namespace
{
/** Box tests between two looks at the clock. */
constexpr std::size_t kTestsPerCheck = 4096;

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

/**
 * Sweep and prune on x: visits every pair of overlapping boxes whose tags differ (all pairs
 * when every tag is distinct), in no particular order, each once as (smaller index, larger).
 * `visit(a, b)` returns false to stop. Returns false if stopped by `visit` or by the deadline.
 */
template <class Visit>
bool sweep(const std::vector<BoundingBox>& boxes, const std::vector<int>* tags, const Deadline* deadline,
           std::size_t* tests, Visit visit)
{
  std::vector<int> order(boxes.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&boxes](int a, int b)
            { return boxes[a].min.x() < boxes[b].min.x() || (boxes[a].min.x() == boxes[b].min.x() && a < b); });
  std::vector<int> active;
  for (int k : order)
  {
    const double x = boxes[k].min.x();
    std::size_t kept = 0;
    for (int a : active)
      if (boxes[a].max.x() >= x)
        active[kept++] = a;
    active.resize(kept);
    for (int a : active)
    {
      if (tags && (*tags)[a] == (*tags)[k])
        continue;
      if (++*tests % kTestsPerCheck == 0 && deadline && deadline->expired())
        return false;
      if (boxes[a].overlaps(boxes[k]) && !visit(std::min(a, k), std::max(a, k)))
        return false;
    }
    active.push_back(k);
  }
  return true;
}

/** 1 if some box of `a` meets some box of `b`, 0 if none does, -1 if the deadline came first. */
int anyOverlap(const std::vector<BoundingBox>& a, const BoundingBox& hull_a, const std::vector<BoundingBox>& b,
               const BoundingBox& hull_b, const Deadline* deadline, std::size_t* tests)
{
  std::vector<BoundingBox> boxes;
  std::vector<int> tags;
  for (const BoundingBox& box : a)
    if (box.overlaps(hull_b))
    {
      boxes.push_back(box);
      tags.push_back(0);
    }
  if (boxes.empty())
    return 0;
  const std::size_t from_a = boxes.size();
  for (const BoundingBox& box : b)
    if (box.overlaps(hull_a))
    {
      boxes.push_back(box);
      tags.push_back(1);
    }
  if (boxes.size() == from_a)
    return 0;
  *tests += a.size() + b.size();
  bool found = false;
  const bool finished = sweep(boxes, &tags, deadline, tests,
                              [&found](int, int)
                              {
                                found = true;
                                return false;
                              });
  if (found)
    return 1;
  return finished ? 0 : -1;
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

std::vector<std::vector<int>> InteractionGraph::clusters(const Scene& scene, double margin, const Deadline* deadline,
                                                         bool* cut)
{
  if (cut)
    *cut = false;
  const int n = static_cast<int>(scene.objects.size());
  std::vector<std::vector<BoundingBox>> boxes(n);
  std::vector<BoundingBox> hull(n);
  for (int i = 0; i < n; ++i)
  {
    boxes[i].reserve(scene.objects[i].hypotheses.size());
    for (const Hypothesis& h : scene.objects[i].hypotheses)
    {
      boxes[i].push_back(BoundingBox::of(scene.objects[i].model, h.pose).inflated(margin));
      hull[i].extend(boxes[i].back());
    }
  }
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  // Candidate pairs: objects whose hulls (over all hypotheses) meet; only those can be linked.
  // Each is then decided on its hypotheses' boxes. If the deadline comes first, the pairs left
  // are linked on their hulls alone: merging clusters is always exact (one cluster is the whole
  // search), only slower.
  bool late = false;
  std::size_t tests = 0;
  sweep(hull, nullptr, nullptr, &tests,
        [&](int i, int j)
        {
          if (find(parent, i) == find(parent, j))
            return true;
          if (!late && deadline && deadline->expired())
            late = true;
          int linked = 1;
          if (!late)
          {
            linked = anyOverlap(boxes[i], hull[i], boxes[j], hull[j], deadline, &tests);
            if (linked < 0)
            {
              late = true;
              linked = 1;
            }
          }
          if (linked > 0)
            unite(parent, i, j);
          return true;
        });
  if (cut)
    *cut = late;
  return groups(n, parent);
}

std::vector<std::vector<int>> InteractionGraph::components(const std::vector<BoundingBox>& boxes, double margin)
{
  const int n = static_cast<int>(boxes.size());
  std::vector<BoundingBox> inflated(n);
  for (int i = 0; i < n; ++i)
    inflated[i] = boxes[i].inflated(margin);
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::size_t tests = 0;
  sweep(inflated, nullptr, nullptr, &tests,
        [&parent](int i, int j)
        {
          unite(parent, i, j);
          return true;
        });
  return groups(n, parent);
}

std::vector<std::vector<int>> InteractionGraph::neighbours(const std::vector<BoundingBox>& boxes)
{
  std::vector<std::vector<int>> out(boxes.size());
  std::size_t tests = 0;
  sweep(boxes, nullptr, nullptr, &tests,
        [&out](int i, int j)
        {
          out[i].push_back(j);
          return true;
        });
  for (std::vector<int>& list : out)
    std::sort(list.begin(), list.end());
  return out;
}

}  // namespace core
}  // namespace physics_mapper
