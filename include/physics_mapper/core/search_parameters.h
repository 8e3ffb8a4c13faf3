/**
 * @file search_parameters.h
 * @brief Settings of the branch-and-bound search (Algorithm 1).
 */
#pragma once

#include <cstddef>
#include <string>

#include "physics_mapper/core/refine_parameters.h"

namespace physics_mapper
{
namespace core
{
/** @brief Which valid configuration the search returns. */
enum class Selection
{
  kMinJitter,      ///< the report's: least total jitter among the valid configurations tested
  kMaxProbability  ///< the first valid configuration taken from the queue (most probable valid)
};

/** @brief How the tests are run. Both give the same choice, verdicts and trace order. */
enum class Strategy
{
  kPaper,  ///< Algorithm 1 literally: every test afresh (the reference baseline)
  kFast    ///< caches pair verdicts for the whole search (see CollisionCache)
};

struct SearchParameters
{
  /** T of Algorithm 1: configurations with p(C) < T are tested but not expanded. */
  double probability_threshold = 0.0;
  /** Anytime budget (s); the best configuration so far is returned when it runs out. */
  double time_budget_sec = 1.0;
  /** At most this many configurations are taken from the queue (0: no limit). */
  std::size_t max_configurations = 10000;
  Selection selection = Selection::kMinJitter;
  Strategy strategy = Strategy::kFast;
  /** `fast` only: decide stability early (PhysicsParameters::min_rest_time_sec and the rest
   *  window) instead of always simulating settle_time_sec. The selected configuration is
   *  always confirmed by the full settle, whose jitter and settled poses are reported. */
  bool early_verdicts = true;
  /** `fast` only: split the scene into independent clusters (docs/performance.md). */
  bool decompose = true;
  /** `fast` only: remember the stability verdict of each contact component. */
  bool memoise_stability = true;
  /** Divide each object's probabilities by their sum before the search (off: as given). */
  bool normalise_probabilities = false;
  /** The refinement after the search (PoseRefiner); its time comes out of time_budget_sec. */
  RefineParameters refine;

  /** @brief Empty when valid, else a message naming the parameter and the allowed range. */
  std::string validate() const;
};

std::string toString(Selection selection);
std::string toString(Strategy strategy);
/** @brief Parses "min_jitter" / "max_probability"; false if unknown. */
bool parseSelection(const std::string& text, Selection* selection);
/** @brief Parses "paper" / "fast"; false if unknown. */
bool parseStrategy(const std::string& text, Strategy* strategy);

}  // namespace core
}  // namespace physics_mapper
