// `wos plan`: the off-line footstep planner (RRT*, Sec. 3.2) or the weighted A* baseline (Sec. 5)
// on one scenario; writes plan.json (docs/planner.md).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"
#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/planning/planner_factory.hpp"
#include "wos/terrain/map_io.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos/viz/map_painter.hpp"

namespace {

using namespace wos;
using namespace wos::planning;

struct PlanOptions {
  std::string scenario, criterion = "steps", output, png, planner = "rrt", params, map, swing;
  std::vector<double> start;
  double budget = 5.0;
  double weight = 5.0;
  std::uint64_t iterations = 0, seed = 1;
  bool tree = false;
  std::vector<std::string> sets;
};

// The plan (and with `tree` the RRT* tree) over the scenario's map picture: the tree's edges thin
// and light (parent's support foot to the child's), the footsteps f^1..f^n numbered and coloured
// by foot, each swing's path dashed, and the apex h of every swing raised above h_min written at
// mid-swing in cm.
void drawPlanPicture(const std::string& path, const Scenario& sc, const PlanningProblem& problem,
                     const PlannerBase& planner, const PlannerParameters& params,
                     const std::string& criterion, bool tree) {
  viz::MapPainter p = viz::paintScenario(sc, *problem.map);
  const PlannerStatistics st = planner.statistics();
  if (tree)
    if (const auto* rrt = dynamic_cast<const FootstepPlanner*>(&planner)) {
      const FootstepTree& t = rrt->tree();
      const viz::Rgba edge = viz::palette::kInk.withAlpha(0.18);
      t.preorder(t.root(), [&](VertexId v) {
        const VertexId u = t.vertex(v).parent;
        if (u != kNoVertex)
          p.drawSegment(t.vertex(u).support.xy(), t.vertex(v).support.xy(), edge, 0.4);
      });
      p.addLegendEntry(
          {viz::Swatch::Line, edge.withAlpha(0.5), fmt::format("tree T ({} vertices)", t.size())});
    }
  const auto plan = planner.bestPlan();
  if (plan) {
    const viz::Rgba swing = viz::palette::kInk.withAlpha(0.55);
    for (const SwingTrajectory& s : plan->steps) {
      std::vector<Vec2> pts;
      for (int k = 0; k <= 12; ++k) pts.push_back(s.atPhase(k / 12.0).position.head<2>());
      p.drawPolyline(pts, swing, 0.8, 3.0);
    }
    viz::FootStyle style;
    style.fillAlpha = 0.6;
    p.drawFootsteps(plan->footsteps, problem.foot, true, style);
    bool raised = false;
    for (const SwingTrajectory& s : plan->steps)
      if (s.apexHeight > params.swing.hMin + 1e-9) {
        const Vec2 apex = s.atPhase(0.5).position.head<2>();
        p.drawDot(apex, 2.5, viz::palette::kGoal);
        p.drawText(apex + Vec2(0.07, 0.05), fmt::format("{:.0f}", 100 * s.apexHeight),
                   viz::palette::kGoal, 13);
        raised = true;
      }
    if (raised)
      p.addLegendEntry({viz::Swatch::Fill, viz::palette::kGoal,
                        fmt::format("apex h [cm] > {:.0f}", 100 * params.swing.hMin)});
    p.addLegendEntry({viz::Swatch::Line, swing, "swing path"});
  }
  p.setTitle(fmt::format("{}: {} plan", sc.name, planner.name() == "rrt" ? "RRT*" : "A*"));
  p.setSubtitle(plan ? fmt::format("{} criterion, cost {:.4g}, {} footsteps, {} iterations",
                                   criterion, st.bestCost, plan->footsteps.size(), st.iterations)
                     : fmt::format("no plan ({} iterations)", st.iterations));
  p.save(path);
}

int run(const PlanOptions& o, const CLI::App& app) {
  const std::string path = resolveScenario(o.scenario);
  // Every output checked before any work: not an input, not the other output, writable.
  checkOutputPaths({{"-o", o.output}, {"--png", o.png}}, {path, o.map, o.params});
  OutputFile out(o.output, "-o");
  const Scenario sc = loadScenario(path);
  const Criterion crit = parseCriterion(o.criterion);
  std::vector<std::string> sets = o.sets;
  if (app.count("--weight")) sets.push_back(fmt::format("astar_weight={}", o.weight));
  const PlannerParameters params = makeParameters(crit, o.params, sets);
  Scenario scn = sc;
  if (!o.start.empty()) {  // --start LX LY LYAW RX RY RYAW (CLI11 checked the count)
    for (double v : o.start)
      if (!std::isfinite(v))
        throw InputError("--start", "--start", "every value must be finite", fmt::format("{}", v));
    scn.startLeft = {Vec2(o.start[0], o.start[1]), o.start[2]};
    scn.startRight = {Vec2(o.start[3], o.start[4]), o.start[5]};
  }
  if (!o.swing.empty()) scn.startSwing = o.swing == "L" ? Foot::Left : Foot::Right;
  PlanningProblem problem;
  if (o.map.empty()) {
    problem = PlanningProblem::fromScenario(scn);
  } else {  // a recorded map (e.g. RUN_DIR/map.json of an on-line walk): unknown cells block
    auto map = std::make_shared<const ElevationMap>(loadElevationMap(o.map));
    if (std::abs(map->resolution() - scn.resolution) > 1e-9)
      throw InputError(o.map, "resolution", "differs from the scenario's",
                       fmt::format("{} m vs {} m", map->resolution(), scn.resolution));
    problem = PlanningProblem::fromScenario(scn, std::move(map));
  }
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
  out.stream() << j.dump(1) << "\n";
  out.commit();
  if (!o.png.empty()) drawPlanPicture(o.png, scn, problem, *planner, params, o.criterion, o.tree);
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
      "Exit codes: 0 plan found, 1 bad input, 2 no plan within the budget, or a goal the\n"
      "reachability analysis proves unreachable (at once); plan.json has success: false.\n"
      "Example: wos plan data/scenarios/rod.yaml --criterion steps --budget 5 --seed 3 -o "
      "plan.json\n"
      "Our measured extensions of the paper's algorithm: --params recommended");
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
  app.add_option("--png", o->png,
                 "Also draw the plan over the map into this picture (PNG, or SVG by extension): "
                 "numbered footsteps, swing paths, raised apex heights");
  app.add_flag("--tree", o->tree, "Include the tree in plan.json and draw it in the --png picture");
  app.add_option("--planner", o->planner, "rrt (the paper's planner) or astar (Sec. 5 baseline)")
      ->check(CLI::IsMember({"rrt", "astar"}))
      ->capture_default_str();
  app.add_option("--weight", o->weight, "Weight w of the A* heuristic (Table 4: 5)")
      ->check(cli::finite() & CLI::Range(1.0, 1e6));
  app.add_option("--params", o->params,
                 "Planner parameters: a YAML file, or the name of a set in data/planner: "
                 "'paper' (the defaults) or 'recommended' (our measured extensions; "
                 "docs/planner.md)");
  app.add_option("--set", o->sets, "Override one parameter, KEY=VALUE (repeatable), e.g. r_b=0.3");
  app.add_flag_callback(
      "--list-parameters",
      [] {
        std::fputs(planning::parameterTableMarkdown().c_str(), stdout);
        throw CLI::Success();
      },
      "Print every parameter key (for --set and --params files) with its group, default, the "
      "paper's value and meaning, as a Markdown table, and exit");
  app.add_option("--map", o->map,
                 "Plan on this saved elevation map instead of the scenario's (a map.json written "
                 "by `wos walk --online`; its unknown cells count as infeasible)")
      ->check(CLI::ExistingFile);
  app.add_option("--start", o->start,
                 "Start stance instead of the scenario's: LX LY LYAW RX RY RYAW [m, rad] (heights "
                 "from the map)")
      ->expected(6);
  app.add_option("--swing", o->swing, "Initial swing foot instead of the scenario's")
      ->check(CLI::IsMember({"L", "R"}));
  return [o, &app]() { return run(*o, app); };
}

const wos::cli::Register reg{
    {"plan", "Plan footsteps on a scenario (RRT* or weighted A*)", setup, 20}};

}  // namespace
