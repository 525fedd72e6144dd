#pragma once
/// @file benchmark.hpp
/// Planning benchmark records (one JSON line per run, `wos bench plan`) and their aggregation
/// into Markdown tables in the layout of the paper's Tables 1-4.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace wos::planning {

/// One planner run of a benchmark campaign.
struct BenchmarkRecord {
  std::string scenario;             ///< scenario name
  std::string planner = "rrt";      ///< "rrt" or "astar"
  std::string criterion = "steps";  ///< steps, height or clearance
  double budgetSeconds = 0;         ///< time budget [s]
  double weight = 0;                ///< A* weight w (0 for RRT*)
  std::uint64_t seed = 0;           ///< RNG seed
  bool success = false;             ///< a footstep reached G
  double cost = 0;                  ///< c(v*) (meaningful if success)
  std::uint64_t iterations = 0;     ///< iterations (A*: expansions)
  std::uint64_t treeSize = 0;       ///< vertices (A*: nodes)
  double planningSeconds = 0;       ///< wall time of solve() [s]
  double bytesPerVertex = 0;        ///< tree memory per vertex [B]
  /// The parameters that differ from the paper's (nonDefaultParameters, A*'s w left out);
  /// "" for the paper's.
  std::string parameters;

  /// The JSON line of this record.
  nlohmann::json toJson() const;
  /// Reads a record (throws nlohmann::json::exception on missing fields).
  static BenchmarkRecord fromJson(const nlohmann::json& j);
};

/// Markdown tables: one per (planner, criterion, parameters), rows per (scenario, budget) in the
/// order first seen, with avg / min / max cost, iterations and tree size averaged over the
/// successful runs (as in the paper), iterations per second and successes / runs.
std::string markdownTables(const std::vector<BenchmarkRecord>& records);

}  // namespace wos::planning
