/**
 * @file map_result.h
 * @brief What one mapping (Mapper::run) gives: the search's result as the map, the scene it
 * indexes, and what the mapping decided around the search.
 */
#pragma once

#include "physics_mapper/core/depth/depth_fit.h"
#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/result/search_result.h"
#include "physics_mapper/core/search/selection_hysteresis.h"

namespace physics_mapper
{
namespace core
{
struct MapResult
{
  /** The search's result (posterior and refinement included), with the hysteresis applied:
   *  when `kept_previous`, its selection is the configuration near the previous map and its
   *  refined poses are cleared (they were of the search's own choice). */
  SearchResult search;
  /** The scene `search` indexes: the hypotheses as given followed by the proposals
   *  (SearchResult::proposed_hypotheses counts them), sanitised when settled ones were added. */
  Scene scene;
  /** prefer_previous switched the selection to one within its margins of the previous map. */
  bool kept_previous = false;
  /** Selected poses by object id when `search.valid` (else empty): the next mapping's previous
   *  map. */
  SelectionHysteresis::Poses selection;
  /** log p(C) of the selection over `scene` (normalised as the search was); -inf without a
   *  selection. Finite where p(C) itself under- or overflows a double. */
  double log_probability = 0.0;
  /** With a depth term and a selection: the selection's fit against the image (all objects). */
  bool has_depth_fit = false;
  ConfigurationFit depth_fit;
};

}  // namespace core
}  // namespace physics_mapper
