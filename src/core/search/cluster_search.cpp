#include "physics_mapper/core/search/internal/cluster_search.h"

#include "physics_mapper/core/search/internal/cluster_run.h"

namespace physics_mapper
{
namespace core
{
ClusterSearch::ClusterSearch(const Scene& scene, const PhysicsParameters& physics, const SearchParameters& search,
                             const SearchHooks& hooks)
    : scene_(scene), physics_(physics), search_(search), hooks_(hooks)
{
}

SearchResult ClusterSearch::run(const Limits& limits)
{
  return ClusterRun(scene_, physics_, search_, hooks_, limits).run();
}

}  // namespace core
}  // namespace physics_mapper
