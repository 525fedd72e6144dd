#pragma once
/// @file bench_common.hpp
/// What the walk campaigns (`wos bench walk`, `wos bench robustness`) and `wos bench plan` share:
/// the stored plans of a directory, shards of a campaign, one walk's JSON record, JSON-lines
/// files and the cells of the walk tables.

#include <cstddef>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wos/core/footstep_plan.hpp"
#include "wos/pipeline/walk.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::cli {

/// A stored plan NAME_seedN.json of a plan directory.
struct StoredPlan {
  std::string scenario;  ///< scenario name (the file name's prefix)
  int seed = 0;          ///< the file name's seed
  std::string path;      ///< plan.json
};

/// The default plan directory: $WOS_DATA_DIR/plans/walks, else data/plans/walks.
std::string defaultPlanDirectory();

/// Every NAME_seedN.json of `dir` (other files ignored), in the order of docs/benchmarks.md: the
/// paper's scenarios in the paper's order, then the others by name, each by seed. Throws
/// InputError naming `dir` and --plans if it is not a directory or holds no plan.
std::vector<StoredPlan> listPlans(const std::string& dir);
/// True if the stored plan of scenario `a`, seed `seedA` comes before that of `b`, `seedB` in
/// that order (listPlans; also the order of merged shards).
bool storedPlanBefore(const std::string& a, int seedA, const std::string& b, int seedB);

/// A plan ready to walk, with its scenario (read before the first walk of a campaign).
struct WalkablePlan {
  std::string scenario;      ///< scenario name
  int seed = 0;              ///< the plan's seed
  std::string path;          ///< plan.json ("" for a plan made in memory)
  std::string scenarioFile;  ///< the scenario's file
  Scenario world;            ///< the scenario
  FootstepPlan plan;         ///< the footsteps
};

/// Reads a stored plan and its scenario (found as wos plan finds it); throws InputError.
WalkablePlan loadStoredPlan(const StoredPlan& p);

/// Walks `p` in MuJoCo with `loop` (pipeline::walkPlan) and returns its walkRecord; the summary
/// goes to `summary` if given.
nlohmann::json walkAndRecord(const WalkablePlan& p, const sim::Robot& robot,
                             const pipeline::WalkLoopOptions& loop,
                             pipeline::WalkSummary* summary = nullptr);

/// A JSON-lines file written by the threads of a campaign, one flushed line per record.
class JsonLinesWriter {
 public:
  /// Creates (truncates) `path`; throws InputError naming `path` and `option` if it cannot, if
  /// it is neither a regular file nor /dev/null, or if it is one of the `inputs`
  /// (checkOutputTarget).
  JsonLinesWriter(const std::string& path, const std::string& option,
                  const std::vector<std::string>& inputs = {});
  /// Appends one line (thread-safe).
  void write(const nlohmann::json& record);

 private:
  std::ofstream out_;
  std::mutex mutex_;
};

/// A campaign shard: the runs whose index mod `count` is `index`.
struct Shard {
  std::size_t index = 0;  ///< this shard, 0 <= index < count
  std::size_t count = 1;  ///< number of shards (>= 1)
  /// True if run `run` belongs to this shard.
  bool holds(std::size_t run) const { return run % count == index; }
};

/// Parses "I/N" (0 <= I < N); throws InputError naming --shard and the text otherwise.
Shard parseShard(const std::string& text);

/// The q-quantile (0 <= q <= 1) of the measured friction ratio over the MPC steps of a walk (each
/// row's peak over its 10 ms), the instants without support (ratio 0) included; 0 if empty.
double frictionQuantile(const std::vector<pipeline::WalkLogRow>& log, double q);

/// One walk's record: summary.json's fields (pipeline::summaryJson) without the planner fields of
/// a request, the scenario's name in "scenario" (its file in "scenario_file"), the plan's seed and
/// path, and the friction percentiles of the log; the loop's fields ("state", "stabilizer",
/// "sensor_seed", ...) are those of `loop`, the options the walk ran with.
nlohmann::json walkRecord(const std::string& scenario, const std::string& scenarioFile, int seed,
                          const std::string& planPath, const pipeline::WalkSummary& s,
                          const std::vector<pipeline::WalkLogRow>& log,
                          const pipeline::WalkLoopOptions& loop);

/// Reads JSON-lines files (empty lines skipped) and calls `each` on every line's value; throws
/// InputError naming the file and `option` if one cannot be read, or the file and the line if a
/// line is not JSON or `each` throws a nlohmann::json::exception or std::invalid_argument on it
/// (a bad record).
void readJsonLines(const std::vector<std::string>& files, const std::string& option,
                   const std::function<void(const nlohmann::json&)>& each);

/// "rod" -> "Rod".
std::string capitalised(std::string s);

/// The cell "yes" / "no" / "no (fell: REASON)" of a walk record: at the goal with no fall.
std::string goalCell(const nlohmann::json& record);

}  // namespace wos::cli
