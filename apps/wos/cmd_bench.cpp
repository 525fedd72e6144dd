// `wos bench plan`: planning campaigns in the layout of the paper's Tables 1-4. One JSON line per
// run (campaigns can be sharded across machines and merged), Markdown tables, progress on stderr.
#include <fmt/format.h>
#include <sys/resource.h>

#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "bench_common.hpp"
#include "bench_robustness.hpp"
#include "bench_walk.hpp"
#include "command.hpp"
#include "parallel_runs.hpp"
#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"
#include "wos/planning/benchmark.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/planning/planner_factory.hpp"
#include "wos/terrain/scenario.hpp"

namespace {

using namespace wos;
using namespace wos::planning;

struct BenchOptions {
  std::vector<std::string> scenarios{"rod", "ditch", "corridor", "maze", "spacious"};
  std::vector<std::string> criteria{"steps"};
  std::vector<double> budgets{1.0};
  int runs = 20;
  int jobs = 1;
  std::string output = "results.jsonl", table, shard = "0/1", planner = "rrt", params;
  std::vector<std::string> sets, from;
  double weight = 5.0;
  std::uint64_t seed = 1, iterations = 0;
};

struct Job {
  std::size_t scenario, criterion, budget;
  int run;
};

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

std::vector<BenchmarkRecord> readRecords(const std::vector<std::string>& files) {
  std::vector<BenchmarkRecord> out;
  cli::readJsonLines(files, "--from",
                     [&](const nlohmann::json& j) { out.push_back(BenchmarkRecord::fromJson(j)); });
  return out;
}

void writeTable(const std::string& path, const std::vector<BenchmarkRecord>& recs) {
  wos::writeTextFile(path, markdownTables(recs), "--table");
}

int runBench(const BenchOptions& o, const CLI::App& app) {
  if (!o.from.empty()) {  // aggregate only
    const auto recs = readRecords(o.from);
    if (o.table.empty())
      std::cout << markdownTables(recs);
    else
      writeTable(o.table, recs);
    return cli::kOk;
  }
  const cli::Shard shard = cli::parseShard(o.shard);
  // Scenarios and one feasibility checker per (scenario, criterion), shared by the threads.
  std::vector<std::string> names, inputs{o.params};
  std::vector<PlanningProblem> problems;
  for (const std::string& s : o.scenarios) {
    inputs.push_back(resolveScenario(s));
    const Scenario sc = loadScenario(inputs.back());
    names.push_back(sc.name);
    problems.push_back(PlanningProblem::fromScenario(sc));
  }
  checkOutputPaths({{"-o", o.output}, {"--table", o.table}}, inputs);
  checkOutputTarget(o.output, "-o");  // not a device or folder (the inputs: checked above)
  std::vector<std::string> sets = o.sets;
  if (app.count("--weight")) sets.push_back(fmt::format("astar_weight={}", o.weight));
  std::vector<PlannerParameters> params;
  std::vector<std::string> labels;  // the parameters that differ from the paper's
  for (const std::string& c : o.criteria) {
    params.push_back(makeParameters(parseCriterion(c), o.params, sets));
    PlannerParameters q = params.back();
    q.astar.weight = PlannerParameters{}.astar.weight;  // w has its own field
    labels.push_back(nonDefaultParameters(q));
  }
  std::map<std::pair<std::size_t, std::size_t>, std::shared_ptr<const FeasibilityChecker>> checkers;
  for (std::size_t s = 0; s < problems.size(); ++s)
    for (std::size_t c = 0; c < params.size(); ++c)
      checkers[{s, c}] =
          std::make_shared<FeasibilityChecker>(problems[s].map, params[c], problems[s].foot);

  std::vector<Job> jobs;
  std::size_t index = 0;
  for (std::size_t c = 0; c < o.criteria.size(); ++c)
    for (std::size_t s = 0; s < problems.size(); ++s)
      for (std::size_t b = 0; b < o.budgets.size(); ++b)
        for (int r = 0; r < o.runs; ++r, ++index)
          if (shard.holds(index)) jobs.push_back({s, c, b, r});

  std::ofstream out(o.output);
  if (!out) throw InputError(o.output, "-o", "cannot write the output file");
  std::vector<BenchmarkRecord> records(jobs.size());
  std::mutex io;
  const cli::ParallelOutcome done =
      cli::runInParallel(jobs.size(), o.jobs, "runs", "successes", [&](std::size_t k) {
        const Job& jb = jobs[k];
        const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(jb.run);
        auto planner = makePlanner(o.planner, params[jb.criterion], seed);
        planner->setup(problems[jb.scenario], checkers.at({jb.scenario, jb.criterion}));
        PlannerTerminationCondition ptc = timeBudget(o.budgets[jb.budget]);
        if (o.iterations > 0) ptc = ptc || iterationBudget(o.iterations);
        planner->solve(ptc);
        const PlannerStatistics st = planner->statistics();
        BenchmarkRecord r;
        r.scenario = names[jb.scenario];
        r.planner = planner->name();
        r.criterion = o.criteria[jb.criterion];
        r.budgetSeconds = o.budgets[jb.budget];
        r.weight = o.planner == "astar" ? params[jb.criterion].astar.weight : 0.0;
        r.seed = seed;
        r.success = planner->bestPlan().has_value();
        r.cost = r.success ? st.bestCost : 0.0;
        r.iterations = st.iterations;
        r.treeSize = st.treeSize;
        r.planningSeconds = st.planningSeconds;
        r.bytesPerVertex = st.memory.bytesPerVertex();
        r.parameters = labels[jb.criterion];
        nlohmann::json line = r.toJson();
        line["process_peak_rss_mb"] = peakRssMb();
        std::lock_guard<std::mutex> lock(io);
        out << line.dump() << "\n";
        out.flush();
        records[k] = r;
        return r.success;
      });
  if (!done.failure.empty()) throw std::runtime_error("a benchmark run failed: " + done.failure);
  if (!o.table.empty()) writeTable(o.table, records);  // every run ended (no failure above)
  std::cerr << fmt::format("{} runs, {} successes -> {}{}; peak RSS {:.0f} MB\n", jobs.size(),
                           done.successes, o.output, o.table.empty() ? "" : ", " + o.table,
                           peakRssMb());
  return cli::kOk;
}

std::function<int()> setup(CLI::App& app) {
  app.description(
      "Benchmarks: `wos bench plan --help` (the paper's planning tables), `wos bench walk --help`\n"
      "(the walk table: every stored plan walked in MuJoCo), `wos bench robustness --help`\n"
      "(sweeps of friction, contacts, model error, sensing, model variants and pushes).");
  app.require_subcommand(1);
  CLI::App* plan = app.add_subcommand("plan", "Planning campaigns: Tables 1-4 of the paper");
  plan->description(
      "Runs the planner RUNS times (seeds SEED, SEED+1, ...) on every scenario x criterion x\n"
      "budget, writes one JSON line per run to -o and Markdown tables (paper layout) to --table.\n"
      "Split a campaign with --shard i/n on n machines, merge with --from a.jsonl b.jsonl.\n"
      "Example: wos bench plan --criteria steps,height --budgets 1,5 --runs 20 --jobs 2 \\\n"
      "           -o results.jsonl --table results.md");
  auto o = std::make_shared<BenchOptions>();
  plan->add_option("--scenarios", o->scenarios, "Scenario names or files")
      ->delimiter(',')
      ->capture_default_str();
  plan->add_option("--criteria", o->criteria, "steps, height, clearance")
      ->delimiter(',')
      ->check(CLI::IsMember({"steps", "height", "clearance"}))
      ->capture_default_str();
  plan->add_option("--budgets", o->budgets, "Time budgets [s]")
      ->delimiter(',')
      ->check(cli::finite() & CLI::PositiveNumber)
      ->capture_default_str();
  plan->add_option("--runs", o->runs, "Runs per cell")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  plan->add_option("--jobs", o->jobs, "Parallel threads")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  plan->add_option("-o,--output", o->output, "JSON lines output")->capture_default_str();
  plan->add_option("--table", o->table, "Markdown tables output");
  plan->add_option("--shard", o->shard, "Run only jobs i, i+n, i+2n, ... (i/n)")
      ->capture_default_str();
  plan->add_option("--planner", o->planner, "rrt or astar")
      ->check(CLI::IsMember({"rrt", "astar"}))
      ->capture_default_str();
  plan->add_option("--weight", o->weight, "A* weight w")
      ->check(cli::finite() & CLI::Range(1.0, 1e6));
  plan->add_option("--seed", o->seed, "First seed")->capture_default_str();
  plan->add_option("--iterations", o->iterations, "Also stop each run after N iterations");
  plan->add_option("--params", o->params,
                   "Planner parameters: a YAML file or a set of data/planner ('paper', "
                   "'recommended')");
  plan->add_option("--set", o->sets, "Override one parameter, KEY=VALUE (repeatable)");
  plan->add_option("--from", o->from, "Only aggregate these JSON-lines files into tables")
      ->check(CLI::ExistingFile);
  const std::function<int()> walk = wos::cli::addBenchWalk(app);
  const std::function<int()> robustness = wos::cli::addBenchRobustness(app);
  CLI::App* walkApp = app.get_subcommand("walk");
  return [o, plan, walk, walkApp, robustness]() {
    if (plan->parsed()) return runBench(*o, *plan);
    return walkApp->parsed() ? walk() : robustness();
  };
}

const wos::cli::Register reg{
    {"bench",
     "Benchmark campaigns (`wos bench plan`: Tables 1-4; `wos bench walk`: walk table; `wos bench "
     "robustness`: robustness sweeps)",
     setup, 80}};

}  // namespace
