// `wos bench walk`: walks every stored plan of a directory (NAME_seedN.json, NAME a scenario) in
// MuJoCo, one JSON line per walk and a Markdown table in the layout of docs/benchmarks.md.
#include "bench_walk.hpp"

#include "bench_common.hpp"
#include "command.hpp"
#include "loop_options.hpp"
#include "parallel_runs.hpp"

#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <nlohmann/json.hpp>
#include <utility>

#include "wos/core/output_file.hpp"
#include "wos/pipeline/walk.hpp"
#include "wos/sim/simulation.hpp"

namespace wos::cli {
namespace {

std::string markdownTable(const std::vector<nlohmann::json>& rows) {
  std::string t =
      "| scenario | seed | steps walked / planned | at the goal, no fall | **strict success** | "
      "flights | stance slip median / max [mm] | peak foot force / weight | friction p50 / p99 / "
      "max | riser contact [s] (peak [N]) | torque / limit, at limit [s] | speed / limit (joint) | "
      "RTF |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int reached = 0, strict = 0;
  for (const nlohmann::json& r : rows) {
    const nlohmann::json& q = r["quality"];
    const bool walked = r["reached_goal"].get<bool>() && !r["fell"].get<bool>();
    const bool ok = r["success"].get<bool>();
    reached += walked ? 1 : 0;
    strict += ok ? 1 : 0;
    const std::string fell = goalCell(r);
    t += fmt::format(
        "| {} | {} | {} / {} | {} | {} | {} | {:.1f} / {:.1f} | {:.2f} | {:.2f} / {:.2f} / {:.2f} "
        "| {:.3f} ({:.0f}) | {:.2f}, {:.2f} | {:.2f} ({}) | {:.1f} |\n",
        capitalised(r["scenario"].get<std::string>()), r["seed"].get<int>(),
        r["steps_taken"].get<int>(), r["steps_planned"].get<int>(), fell, ok ? "**yes**" : "no",
        q["flights"].get<int>(), 1e3 * q["median_stance_slip_m"].get<double>(),
        1e3 * q["max_stance_slip_m"].get<double>(), q["peak_foot_force_over_weight"].get<double>(),
        q["friction_ratio_p50"].get<double>(), q["friction_ratio_p99"].get<double>(),
        q["friction_ratio_max"].get<double>(), q["riser_contact_time_s"].get<double>(),
        q["max_riser_force_n"].get<double>(), q["max_torque_over_limit"].get<double>(),
        q["torque_saturation_time_s"].get<double>(), q["max_speed_over_limit"].get<double>(),
        q["max_speed_joint"].get<std::string>(), r["real_time_factor"].get<double>());
  }
  t += fmt::format(
      "\n{} of {} walks reach the goal with no fall; {} of {} succeed under the strict "
      "definition (docs/simulation.md, \"A good walk\").\n",
      reached, rows.size(), strict, rows.size());
  return t;
}

}  // namespace

std::function<int()> addBenchWalk(CLI::App& bench) {
  struct Options {
    std::string plans, output = "walks.jsonl", table, robot, shard = "0/1";
    std::vector<std::string> from;
    int jobs = 1;
    pipeline::WalkLoopOptions loop;
  };
  auto o = std::make_shared<Options>();
  CLI::App* walk = bench.add_subcommand("walk", "Walk campaigns: every stored plan of a directory");
  walk->description(
      "Walks every plan NAME_seedN.json of --plans (NAME: a scenario, found as wos plan finds it)\n"
      "in MuJoCo with the default controller, writes one JSON line per walk to -o (summary.json's\n"
      "fields) and the walk table of docs/benchmarks.md to --table. Nothing is written per run.\n"
      "Example: wos bench walk --plans data/plans/walks --jobs 2 -o walks.jsonl --table walks.md");
  walk->add_option("--plans", o->plans,
                   "Directory of stored plans (default: data/plans/walks, or "
                   "$WOS_DATA_DIR/plans/walks)");
  walk->add_option("-o,--output", o->output, "JSON lines output")->capture_default_str();
  walk->add_option("--table", o->table, "Markdown table output");
  walk->add_option("--robot", o->robot,
                   "Robot profile (.yaml) or MJCF (default: data/robots/hrp4like.yaml)");
  addContactOptions(*walk, o->loop);
  walk->add_option("--armature-scale", o->loop.armatureScale,
                   "Scale of the robot model's joint armatures")
      ->check(finite())
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  walk->add_option("--model-error", o->loop.modelErrorSeed,
                   "Perturb the simulated robot's link masses (+-10 %) and centres of mass (up to "
                   "1 cm) with this seed in every walk (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  walk->add_flag("--ground-truth-state", o->loop.groundTruthState,
                 "The controller reads the simulator's exact state (default: its sensors through "
                 "the estimator, as wos walk's)");
  walk->add_option("--sensor-seed", o->loop.sensors.seed,
                   "Seed of the simulated sensors' noise and biases")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  addStabilizerOptions(*walk, o->loop);
  addSwingFeedbackOptions(*walk, o->loop);
  addLocalizationOption(*walk, o->loop);
  walk->add_option(
          "--landing-lift-ramp", o->loop.swingLimits.landingLiftRamp,
          "Smooth swing profiles: the minimum lift tapers to 0 over this much of the toe's "
          "travel before the landing [m] (as wos walk's)")
      ->check(finite())
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  addStepAdjustmentOptions(*walk, o->loop);
  walk->add_option("--jobs", o->jobs, "Parallel walks")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  walk->add_option("--shard", o->shard,
                   "Walk only the plans whose index (in name order) mod N is I (I/N), e.g. one "
                   "shard per host (docs/benchmarks.md, \"Campaigns across hosts\")")
      ->capture_default_str();
  walk->add_option("--from", o->from,
                   "Walk nothing: build the table from these JSON-lines files (the shards' -o)");
  return [o]() {
    if (!o->from.empty()) {  // merge shards: the rows in plan order, as one campaign's
      std::vector<nlohmann::json> rows;
      readJsonLines(o->from, "--from", [&](const nlohmann::json& j) { rows.push_back(j); });
      std::stable_sort(rows.begin(), rows.end(),
                       [](const nlohmann::json& a, const nlohmann::json& b) {
                         return storedPlanBefore(a.value("scenario", ""), a.value("seed", 0),
                                                 b.value("scenario", ""), b.value("seed", 0));
                       });
      const std::string table = markdownTable(rows);
      if (o->table.empty())
        std::cout << table;
      else
        wos::writeTextFile(o->table, table, "--table");
      return kOk;
    }
    const Shard shard = parseShard(o->shard);
    std::vector<StoredPlan> plans;
    {
      const std::vector<StoredPlan> all =
          listPlans(o->plans.empty() ? defaultPlanDirectory() : o->plans);
      for (std::size_t k = 0; k < all.size(); ++k)
        if (shard.holds(k)) plans.push_back(all[k]);
    }
    // Everything is read before the first walk: a bad file stops the campaign at once.
    std::vector<WalkablePlan> walks;
    for (const StoredPlan& p : plans) walks.push_back(loadStoredPlan(p));
    const sim::Robot robot = sim::readRobot(o->robot);  // named once, before any walk
    for (const std::string& w : robot.warnings) spdlog::warn("{}: {}", robot.profile.model, w);
    std::vector<std::string> inputs{o->robot, robot.profile.model};
    for (const StoredPlan& p : plans) inputs.push_back(p.path);
    checkOutputPaths({{"--output", o->output}, {"--table", o->table}}, inputs);
    JsonLinesWriter out(o->output, "--output");
    std::vector<nlohmann::json> rows(plans.size());
    const ParallelOutcome done = runInParallel(
        plans.size(), o->jobs, "walks", "strict successes",
        [&](std::size_t k) {
          rows[k] = walkAndRecord(walks[k], robot, o->loop);
          out.write(rows[k]);
          return rows[k]["success"].get<bool>();
        },
        [&](std::size_t k) { return plans[k].path; });
    if (!done.failure.empty()) throw std::runtime_error("a walk failed to run: " + done.failure);
    const std::string table = markdownTable(rows);
    if (o->table.empty())
      std::cout << table;
    else
      wos::writeTextFile(o->table, table, "--table");
    std::cerr << fmt::format("{} walks, {} successes under the strict definition -> {}{}\n",
                             plans.size(), done.successes, o->output,
                             o->table.empty() ? "" : ", " + o->table);
    return kOk;
  };
}

}  // namespace wos::cli
