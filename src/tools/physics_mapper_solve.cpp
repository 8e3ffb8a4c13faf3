/**
 * @file physics_mapper_solve.cpp
 * @brief Batch solver of the evaluation: reads one scene problem per line of JSON on
 * stdin, runs Algorithm 1 (Sec. III-C) on it and writes one JSON result per line on stdout, in
 * input order, flushed after each line so that a harness can stream problems through one
 * process. Formats: docs/evaluation_protocol.md.
 *
 * A line that cannot be solved (bad JSON, bad values) gives {"id", "ok": false, "error"} and the
 * solver goes on with the next line. Exit status 0 at end of input.
 *
 * Usage: physics_mapper_solve < problems.jsonl > results.jsonl
 */
#include <iostream>
#include <string>

#include "physics_mapper/core/proposing_search.h"
#include "physics_mapper/core/input_error.h"
#include "scene_json.h"

int main(int argc, char** argv)
{
  if (argc > 1)
  {
    std::cerr << "usage: " << argv[0] << " < problems.jsonl > results.jsonl (one JSON problem per line)\n";
    return 2;
  }
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line))
  {
    if (line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    std::string id;
    nlohmann::json out;
    try
    {
      const nlohmann::json input = nlohmann::json::parse(line);
      if (input.is_object() && input.contains("id"))
        id = input.at("id").is_string() ? input.at("id").get<std::string>() : input.at("id").dump();
      const physics_mapper::tools::Problem problem = physics_mapper::tools::problemFromJson(input);
      // With proposals the result indexes the hypotheses sent followed by the proposals.
      physics_mapper::core::ProposingSearch search(problem.scene, problem.physics, problem.search);
      out = physics_mapper::tools::resultToJson(problem.id, search.run(), problem.trace);
    }
    catch (const std::exception& e)  // JSON parse, JsonInputError, core InputError
    {
      out = nlohmann::json{{"id", id}, {"ok", false}, {"error", e.what()}};
    }
    std::cout << out.dump() << "\n" << std::flush;
  }
  return 0;
}
