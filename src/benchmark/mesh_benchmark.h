/**
 * @file mesh_benchmark.h
 * @brief Mesh rows of the benchmark: convex parts against their box equivalents.
 */
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "physics_mapper/core/model/scene.h"
#include "physics_mapper/core/result/search_result.h"

namespace physics_mapper
{
namespace benchmark
{
/** Which searches of the YCB pile to run: with all the other mesh rows (both), or only it. */
enum class YcbRuns
{
  kAll,      ///< every mesh row, the YCB pile with and without the jitter bound
  kBoth,     ///< only the YCB pile's two searches (and their agreement)
  kBound,    ///< only its search with the jitter bound (profiling)
  kNoBound,  ///< only its search without the bound (profiling)
};

/** @brief A 64-bit digest (FNV-1a) of a search's whole result, bit for bit: the selection, its
 *  jitter, object jitters and settled poses, the counters and every trace entry (ranks,
 *  probabilities, outcome, jitter, flags, detail). Equal digests: identical searches. */
std::uint64_t searchDigest(const core::SearchResult& result);

/**
 * @brief Prints the cost of a convex-convex pair test and of a 3-cube settle against boxes, and
 * the search time of the report's pyramid with mesh cubes; appends JSON records to `json`
 * (comma-separated objects) when given. With `ycb_max_vertices` >= 4, the YCB pile is also
 * searched with every part cut to that many vertices (an estimate for a vertex limit). The YCB
 * pile is searched exhaustively with the jitter bound (as the node runs) and without it.
 * @return false if the bound's search disagrees with the one without (selection, jitter,
 * settled poses, verdicts)
 */
bool meshRows(bool quick, std::ostream& out, std::ostream* json, int ycb_max_vertices = 0,
              YcbRuns ycb_runs = YcbRuns::kAll);

/** @brief The YCB pile of `dir`/pile.json with M noisy hypotheses per object (seeded); false if
 *  the file is missing. */
bool ycbPile(const std::string& dir, int hypotheses, unsigned seed, core::Scene* scene);

}  // namespace benchmark
}  // namespace physics_mapper
