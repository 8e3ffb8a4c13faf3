#include "physics_mapper/core/model/scene.h"

#include <limits>

namespace physics_mapper
{
namespace core
{
double Scene::configurationCount() const
{
  double count = objects.empty() ? 0.0 : 1.0;
  for (const SceneObject& o : objects)
  {
    count *= static_cast<double>(o.hypotheses.size());
    if (count > std::numeric_limits<double>::max())
      return std::numeric_limits<double>::max();
  }
  return count;
}

}  // namespace core
}  // namespace physics_mapper
