/**
 * @file benchmark_mapping.h
 * @brief The benchmarks' searches, through the core's entry point (core::Mapper) as the node's
 * and the solver's are.
 */
#pragma once

#include "physics_mapper/core/depth/depth_fit.h"
#include "physics_mapper/core/mapping/mapper.h"
#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/physics/physics_parameters.h"
#include "physics_mapper/core/result/search_result.h"
#include "physics_mapper/core/search/search_parameters.h"

namespace physics_mapper
{
namespace benchmark
{
/** @brief One mapping of `scene` (not the live map), scored against `depth` when given (a fit
 *  of `scene`: the benchmarks propose nothing); its search result. */
inline core::SearchResult mapScene(const core::Scene& scene, const core::PhysicsParameters& physics,
                                   const core::SearchParameters& search, const core::DepthFit* depth = nullptr)
{
  core::MapperParameters parameters;
  parameters.physics = physics;
  parameters.search = search;
  core::Mapper::Context context;
  context.depth = depth;
  return core::Mapper(scene, parameters).run(context).search;
}

}  // namespace benchmark
}  // namespace physics_mapper
