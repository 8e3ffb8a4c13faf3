/**
 * @file physics_mapper_solve.cpp
 * @brief Batch solver of the evaluation: reads one scene problem per line of
 * JSON on stdin, runs Algorithm 1 (Sec. III-C) on it and writes one JSON result
 * per line on stdout, in input order, flushed after each line so that a harness
 * can stream problems through one process. Formats:
 * docs/evaluation_protocol.md.
 *
 * A line that cannot be solved (bad JSON, bad values) gives {"id", "ok": false,
 * "error"} and the solver goes on with the next line. Exit status 0 at end of
 * input.
 *
 * Usage: physics_mapper_solve < problems.jsonl > results.jsonl
 */
#include <iostream>
#include <memory>
#include <string>

#include "physics_mapper/core/common/input_error.h"
#include "physics_mapper/core/depth/depth_fit.h"
#include "physics_mapper/core/search/configuration_search.h"
#include "physics_mapper/core/search/proposing_search.h"
#include "scene_json.h"

int main(int argc, char **argv) {
  if (argc > 1) {
    std::cerr
        << "usage: " << argv[0]
        << " < problems.jsonl > results.jsonl (one JSON problem per line)\n";
    return 2;
  }
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    std::string id;
    nlohmann::json out;
    try {
      const nlohmann::json input = nlohmann::json::parse(line);
      if (input.is_object() && input.contains("id"))
        id = input.at("id").is_string() ? input.at("id").get<std::string>()
                                        : input.at("id").dump();
      const physics_mapper::tools::Problem problem =
          physics_mapper::tools::problemFromJson(input);
      // With a depth image, every valid configuration is scored against it
      // (visual validation).
      std::unique_ptr<physics_mapper::core::DepthFit> fit;
      physics_mapper::core::SearchHooks hooks;
      if (problem.has_depth) {
        fit.reset(new physics_mapper::core::DepthFit(
            problem.scene, problem.camera, problem.depth));
        hooks.configuration_scorer = fit->scorer();
      }
      // With proposals (no depth) the result indexes the hypotheses sent
      // followed by the proposals.
      const physics_mapper::core::SearchResult result =
          fit ? physics_mapper::core::ConfigurationSearch(
                    problem.scene, problem.physics, problem.search, hooks)
                    .run()
              : physics_mapper::core::ProposingSearch(
                    problem.scene, problem.physics, problem.search)
                    .run();
      out = physics_mapper::tools::resultToJson(problem.id, result,
                                                problem.trace);
      out["depth_fit"] = -1.0;
      if (fit && !result.selected.empty())
        out["depth_fit"] = fit->evaluate(result.selected).fit;
    } catch (
        const std::exception &e) // JSON parse, JsonInputError, core InputError
    {
      out = nlohmann::json{{"id", id}, {"ok", false}, {"error", e.what()}};
    }
    std::cout << out.dump() << "\n" << std::flush;
  }
  return 0;
}
