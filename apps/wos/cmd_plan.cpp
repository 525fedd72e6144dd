// `wos plan`: the off-line footstep planner (RRT*, Sec. 3.2) or the weighted A* baseline (Sec. 5)
// on one scenario; writes plan.json (docs/planner.md).
#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "wos/core/error.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/planning/planner_factory.hpp"
#include "wos/terrain/scenario.hpp"

namespace {

using namespace wos;
using namespace wos::planning;

struct PlanOptions {
  std::string scenario, criterion = "steps", output, png, planner = "rrt", params;
  double budget = 5.0;
  double weight = 5.0;
  std::uint64_t iterations = 0, seed = 1;
  bool tree = false;
  std::vector<std::string> sets;
};

int run(const PlanOptions& o, const CLI::App& app) {
  if (!o.png.empty())
    throw InputError("--png", "png",
                     "PNG output needs the viz module (include/wos/viz), not in this build yet");
  const std::string path = resolveScenario(o.scenario);
  const Scenario sc = loadScenario(path);
  const Criterion crit = parseCriterion(o.criterion);
  std::vector<std::string> sets = o.sets;
  if (app.count("--weight")) sets.push_back(fmt::format("astar_weight={}", o.weight));
  const PlannerParameters params = makeParameters(crit, o.params, sets);
  const PlanningProblem problem = PlanningProblem::fromScenario(sc);
  auto planner = makePlanner(o.planner, params, o.seed);
  PlannerStatus st = planner->setup(problem);
  if (st == PlannerStatus::InvalidStart || st == PlannerStatus::InvalidGoal)
    throw InputError(path, st == PlannerStatus::InvalidStart ? "start" : "goal",
                     planner->message());
  PlannerTerminationCondition ptc = timeBudget(o.budget);
  if (o.iterations > 0) ptc = ptc || iterationBudget(o.iterations);
  st = planner->solve(ptc);
  PlanRunInfo info;
  info.scenario = path;
  info.criterion = crit;
  info.seed = o.seed;
  info.budgetSeconds = o.budget;
  info.iterationBudget = o.iterations;
  info.parameters = params;
  info.foot = problem.foot;
  const nlohmann::json j = planToJson(*planner, st, info, o.tree);
  std::ofstream out(o.output);
  if (!out) throw InputError(o.output, "-o", "cannot write the output file");
  out << j.dump(1) << "\n";
  const PlannerStatistics s = planner->statistics();
  if (j["success"].get<bool>()) {
    std::cout << fmt::format(
        "{}: plan of {} steps, cost {:.4g} ({}), {} iterations, tree {} vertices, {:.3f} s -> {}\n",
        sc.name, j["steps_count"].get<std::size_t>(), s.bestCost, o.criterion, s.iterations,
        s.treeSize, s.planningSeconds, o.output);
    return cli::kOk;
  }
  std::cerr << fmt::format("{}: no plan: {} ({}); wrote {}\n", sc.name, planner->message(),
                           toString(st), o.output);
  return cli::kNoSolution;
}

std::function<int()> setup(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  app.description(
      "Plan footsteps from the scenario's start stance to its goal region.\n"
      "The RRT*-like planner of the paper (Sec. 3.2) by default, or the weighted A* baseline.\n"
      "Exit codes: 0 plan found, 1 bad input, 2 no plan within the budget (success: false).\n"
      "Example: wos plan data/scenarios/rod.yaml --criterion steps --budget 5 --seed 3 -o "
      "plan.json");
  app.add_option("scenario", o->scenario, "Scenario file, or a name in data/scenarios (rod, ...)")
      ->required();
  app.add_option("--criterion", o->criterion, "Optimality criterion (Sec. 3.2.2)")
      ->check(CLI::IsMember({"steps", "height", "clearance"}))
      ->capture_default_str();
  app.add_option("--budget", o->budget, "Time budget Delta T [s]")
      ->check(cli::finite() & CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--iterations", o->iterations,
                 "Also stop after N iterations (deterministic with --seed)");
  app.add_option("--seed", o->seed, "Random seed of the RRT* planner")->capture_default_str();
  app.add_option("-o,--output", o->output, "Output plan.json")->required();
  app.add_option("--png", o->png, "Also draw the plan over the map into this PNG");
  app.add_flag("--tree", o->tree, "Include the tree in plan.json (and in the PNG)");
  app.add_option("--planner", o->planner, "rrt (the paper's planner) or astar (Sec. 5 baseline)")
      ->check(CLI::IsMember({"rrt", "astar"}))
      ->capture_default_str();
  app.add_option("--weight", o->weight, "Weight w of the A* heuristic (Table 4: 5)")
      ->check(cli::finite() & CLI::Range(1.0, 1e6));
  app.add_option("--params", o->params, "Planner parameters YAML (docs/planner.md)")
      ->check(CLI::ExistingFile);
  app.add_option("--set", o->sets, "Override one parameter, KEY=VALUE (repeatable), e.g. r_b=0.3");
  return [o, &app]() { return run(*o, app); };
}

const wos::cli::Register reg{
    {"plan", "Plan footsteps on a scenario (RRT* or weighted A*)", setup, 20}};

}  // namespace
