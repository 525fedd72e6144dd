// `wos bench robustness`: sweeps of walks over stored (and fresh) plans in MuJoCo, one JSON line
// per run, the Markdown tables and the plot of the survived push impulse
// (docs/benchmarks-history.md, "Robustness").
#include "bench_robustness.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>

#include <spdlog/spdlog.h>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "bench_common.hpp"
#include "command.hpp"
#include "loop_options.hpp"
#include "parallel_runs.hpp"
#include "robustness.hpp"
#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"
#include "wos/pipeline/walk.hpp"
#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/planner_factory.hpp"
#include "wos/sim/simulation.hpp"

namespace wos::cli {
namespace {

namespace fs = std::filesystem;

struct Options {
  std::string plans, out = "robustness", shard = "0/1", sweep = "all", robot;
  std::string pushPlans = "spacious_seed4,rod_seed1";
  std::vector<std::string> tables;
  int jobs = 1;
  std::size_t limit = 0, fresh = 0, pushNth = 4;
  std::uint64_t freshIterations = 80000;
  double maxImpulse = 40.0, resolution = 0.5, pushDuration = 0.1, afterPush = 3.0;
  // The loop options every walk of the campaign starts from: the defaults with the command
  // line's stabiliser, swing feedback and step adjustment options.
  pipeline::WalkLoopOptions base;
};

// A plan of a sweep's list: a walkable plan, or a fresh one the planner did not find.
struct PlanSlot {
  WalkablePlan walk;
  std::string set = "stored";  // "stored" or "fresh"
  bool planned = true;
};

// The paper's scenarios, for the fresh plans.
const std::vector<std::string> kFreshScenarios{"rod", "ditch", "corridor", "maze", "spacious"};

// A fresh plan as `wos walk SCENARIO --robot R` makes one (the robot's sole, body radii and
// planner parameters, the enlarged footprint), with the recommended planner parameters and an
// iteration budget (deterministic).
PlanSlot planFresh(const std::string& scenario, int seed, std::uint64_t iterations,
                   const sim::Robot& robot) {
  PlanSlot slot;
  slot.set = "fresh";
  slot.walk.scenario = scenario;
  slot.walk.seed = seed;
  slot.walk.scenarioFile = planning::resolveScenario(scenario);
  slot.walk.world = loadScenario(slot.walk.scenarioFile);
  const pipeline::WalkRequest defaults =
      pipeline::forRobot(pipeline::WalkRequest{}, robot, slot.walk.world);
  planning::PlannerParameters params = pipeline::withRobotParameters(
      planning::makeParameters(planning::Criterion::Steps, "recommended", {}), robot);
  pipeline::applyBodyModel(defaults, params);
  params.footprintMargin = defaults.footprintMargin;
  planning::FootstepPlanner planner(params, static_cast<std::uint64_t>(seed));
  const planning::PlanningProblem problem =
      planning::PlanningProblem::fromScenario(slot.walk.world);
  if (planning::readyToSolve(planner.setup(problem)))
    planner.solve(planning::iterationBudget(iterations));
  const std::optional<FootstepPlan> plan = planner.bestPlan();
  slot.planned = plan.has_value();
  if (plan) slot.walk.plan = *plan;
  return slot;
}

// When the pushed step's single support begins and how long it lasts, from the plan the loop
// walks (retimed at construction: pushes do not change it).
struct PushTiming {
  std::size_t step = 0;      // index into the plan's steps
  double start = 0.0;        // [s]
  double singleSupport = 0;  // [s]
  double heading = 0.0;      // yaw of the step's support sole, as planned [rad]
  double mass = 0.0;         // the robot's mass [kg]
};

PushTiming pushTiming(const WalkablePlan& p, const sim::Robot& robot, std::size_t nth) {
  const pipeline::WalkLoop loop(p.world, robot, p.plan, pipeline::WalkLoopOptions{});
  PushTiming t;
  t.step = pushStep(p.plan, nth);
  t.start = loop.stepStart(t.step);
  t.singleSupport = loop.plan().steps[t.step].singleSupportDuration;
  t.heading = p.plan.footsteps[t.step + 1].theta;  // step k: f^k -> f^(k+2) over f^(k+1)
  t.mass = loop.robotMass();
  return t;
}

// A walk with one push that stops `after` [s] after the push ends (or at the walk's end).
struct PushedWalk {
  pipeline::WalkSummary summary;
  std::vector<pipeline::WalkLogRow> log;
  pipeline::WalkLoopOptions options;  // the options it ran with
};

PushedWalk pushedWalk(const WalkablePlan& p, const sim::Robot& robot, const pipeline::Push& push,
                      double after, const pipeline::WalkLoopOptions& base) {
  pipeline::WalkLoopOptions o = base;
  o.pushes = {push};
  PushedWalk w;
  w.options = o;
  pipeline::WalkLoop loop(p.world, robot, p.plan, o);
  const double stop = push.start + push.duration + after;
  const auto t0 = std::chrono::steady_clock::now();
  while (loop.time() < stop - 1e-9 && loop.stepMpc()) {
  }
  w.summary.planned = true;
  w.summary.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  pipeline::fillSummary(loop, p.plan, p.world.goal, w.summary);
  w.summary.realTimeFactor =
      w.summary.wallTime > 0.0 ? w.summary.simTime / w.summary.wallTime : 0.0;
  w.log = loop.log();
  return w;
}

// The unpushed walk's state when a push begins, and the LIPM bound on the push it can take
// without a step (lipmPushBound): its DCM from the last log row at or before `start` (the true
// CoM and a backward difference of it), the support sole as measured, omega from the CoM's height
// above that sole.
nlohmann::json pushBoundRecord(const std::vector<pipeline::WalkLogRow>& log, double start,
                               const WalkablePlan& p, const PushTiming& timing, const Vec2& world,
                               double duration) {
  std::size_t k = 0;
  while (k + 1 < log.size() && log[k + 1].t <= start + 1e-9) ++k;
  if (k == 0 || log[k].t > start + 1e-9) return nullptr;
  const pipeline::WalkLogRow& r = log[k];
  const double dt = r.t - log[k - 1].t;
  if (!(dt > 0.0)) return nullptr;
  const Foot support = p.plan.footsteps[timing.step + 1].foot;
  const Vec3& sole = support == Foot::Left ? r.leftFoot : r.rightFoot;
  const double height = r.comTrue.z() - sole.z();
  if (!(height > 0.0)) return nullptr;
  const double omega = std::sqrt(kGravity / height);
  const Vec3 velocity = (r.comTrue - log[k - 1].comTrue) / dt;
  const Vec2 dcm = r.comTrue.head<2>() + velocity.head<2>() / omega;
  const double margin = supportMargin(dcm, sole.head<2>(), timing.heading,
                                      0.5 * p.world.foot.length, 0.5 * p.world.foot.width, world);
  return {{"dcm_margin_m", margin},
          {"omega_per_s", omega},
          {"mass_kg", timing.mass},
          {"state_time_s", r.t},
          {"impulse_ns", lipmPushBound(margin, timing.mass, omega, duration)}};
}

bool flatPlan(const FootstepPlan& plan) {
  return std::all_of(plan.footsteps.begin(), plan.footsteps.end(), [&](const Footstep& f) {
    return std::abs(f.position.z() - plan.footsteps[0].position.z()) <= 0.01;
  });
}

nlohmann::json pushRecord(const WalkablePlan& p, const sim::Robot& robot, const PushCase& c,
                          const PushTiming& timing, const Options& o) {
  pipeline::Push push;
  push.start = timing.start + c.phase * timing.singleSupport;
  push.duration = o.pushDuration;
  std::map<double, PushedWalk> walks;
  const Vec2 world = Eigen::Rotation2Dd(timing.heading) * c.unit;
  const ImpulseBisection b = bisectImpulse(o.maxImpulse, o.resolution, [&](double impulse) {
    const Vec2 f = world * impulse / o.pushDuration;
    push.force = Vec3(f.x(), f.y(), 0.0);
    PushedWalk w = pushedWalk(p, robot, push, o.afterPush, o.base);
    const bool survived = !w.summary.fell;
    walks[impulse] = std::move(w);
    return survived;
  });
  const PushedWalk& best = walks.at(b.survived);
  nlohmann::json j =
      walkRecord(p.scenario, p.scenarioFile, p.seed, p.path, best.summary, best.log, best.options);
  j["parameters"] = {
      {"direction", c.direction},
      {"frame", "support sole"},
      {"support_foot", std::string(toString(p.plan.footsteps[timing.step + 1].foot))},
      {"heading_rad", timing.heading},
      {"direction_world", {world.x(), world.y()}},
      {"phase", c.phase},
      {"terrain", flatPlan(p.plan) ? "flat" : "staircase"},
      {"push_step", timing.step + 1},
      {"single_support_start_s", timing.start},
      {"single_support_s", timing.singleSupport},
      {"push_start_s", push.start},
      {"push_duration_s", o.pushDuration},
      {"max_impulse_ns", o.maxImpulse},
      {"resolution_ns", o.resolution},
      {"stop_after_push_s", o.afterPush}};
  j["point"] = fmt::format("{} {:.0f} %", c.direction, 100.0 * c.phase);
  // Every trial walks the same until the push begins.
  j["lipm_bound"] =
      pushBoundRecord(walks.begin()->second.log, push.start, p, timing, world, o.pushDuration);
  j["survived_impulse_ns"] = b.survived;
  j["first_fall_impulse_ns"] = b.firstFall;
  j["first_fall_reason"] =
      b.firstFall >= 0.0 ? walks.at(b.firstFall).summary.fallReason : std::string();
  j["censored"] = b.censored;
  j["falls_unpushed"] = b.fallsUnpushed;
  j["trials"] = nlohmann::json::array();
  for (const auto& [impulse, survived] : b.trials)
    j["trials"].push_back({{"impulse_ns", impulse}, {"survived", survived}});
  return j;
}

// Refuses DIR/robustness.md and DIR/impulse.png if one of them is one of the `inputs` (before
// the work that fills them).
void checkOutputs(const fs::path& dir, const std::vector<std::string>& inputs) {
  checkOutputPaths(
      {{"--out", (dir / "robustness.md").string()}, {"--out", (dir / "impulse.png").string()}},
      inputs);
}

// DIR/robustness.md and DIR/impulse.png (checkOutputs first).
void writeOutputs(const std::vector<nlohmann::json>& records, const fs::path& dir) {
  wos::writeTextFile((dir / "robustness.md").string(), robustnessTables(records), "--out");
  drawImpulsePlot(records, (dir / "impulse.png").string());
}

int runRobustness(const Options& o) {
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out)) throw InputError(o.out, "--out", "cannot create directory");
  const fs::path dir(o.out);
  if (!o.tables.empty()) {  // rebuild the tables and the plot from JSON lines of any shards
    checkOutputs(dir, o.tables);
    std::vector<nlohmann::json> records;
    readJsonLines(o.tables, "--tables", [&](const nlohmann::json& j) {
      if (!j.is_object() || !j.contains("sweep") || !j.contains("run_index"))
        throw std::invalid_argument("not a robustness record (no \"sweep\" or \"run_index\")");
      records.push_back(j);
    });
    writeOutputs(records, dir);
    std::cerr << fmt::format("{} records -> {}\n", records.size(),
                             (dir / "robustness.md").string());
    return kOk;
  }
  const std::vector<std::string> sweeps = parseSweeps(o.sweep);
  const Shard shard = parseShard(o.shard);
  const std::string planDir = o.plans.empty() ? defaultPlanDirectory() : o.plans;
  const std::vector<StoredPlan> stored = listPlans(planDir);

  // The plan lists: the first --limit plans of each scenario (every sweep but push, and the fresh
  // plans after them for friction), the --push-plans (push).
  std::vector<StoredPlan> limited;
  std::map<std::string, std::size_t> perScenario;
  for (const StoredPlan& p : stored)
    if (o.limit == 0 || perScenario[p.scenario]++ < o.limit) limited.push_back(p);
  std::vector<StoredPlan> pushPlans;
  const bool pushes = std::find(sweeps.begin(), sweeps.end(), "push") != sweeps.end();
  for (std::size_t at = 0; pushes && at <= o.pushPlans.size();) {
    const std::size_t comma = std::min(o.pushPlans.find(',', at), o.pushPlans.size());
    const std::string name = o.pushPlans.substr(at, comma - at);
    const auto it = std::find_if(stored.begin(), stored.end(), [&](const StoredPlan& p) {
      return fs::path(p.path).stem().string() == name;
    });
    if (it == stored.end())
      throw InputError(planDir, "--push-plans", "no such NAME_seedN.json plan", name);
    pushPlans.push_back(*it);
    at = comma + 1;
  }
  std::vector<std::pair<std::string, int>> freshSpecs;
  for (const std::string& s : kFreshScenarios)
    for (std::size_t k = 0; k < o.fresh; ++k) freshSpecs.emplace_back(s, 101 + static_cast<int>(k));

  std::vector<std::size_t> counts;
  for (const std::string& s : sweeps)
    counts.push_back(s == "push"       ? pushPlans.size()
                     : s == "friction" ? limited.size() + freshSpecs.size()
                                       : limited.size());
  const std::vector<RobustnessRun> runs = campaignRuns(sweeps, counts, shard);

  // Everything this shard walks is read (or planned) before the first walk.
  std::vector<PlanSlot> storedSlots(limited.size()), pushSlots(pushPlans.size()),
      freshSlots(freshSpecs.size());
  std::vector<char> freshNeeded(freshSpecs.size(), 0);
  for (const RobustnessRun& r : runs) {
    if (r.sweep == "push") {
      if (pushSlots[r.plan].walk.path.empty())
        pushSlots[r.plan].walk = loadStoredPlan(pushPlans[r.plan]);
    } else if (r.plan < limited.size()) {
      if (storedSlots[r.plan].walk.path.empty())
        storedSlots[r.plan].walk = loadStoredPlan(limited[r.plan]);
    } else {
      freshNeeded[r.plan - limited.size()] = 1;
    }
  }
  const sim::Robot robot = sim::readRobot(o.robot);  // named once, before any plan or walk
  for (const std::string& w : robot.warnings) spdlog::warn("{}: {}", robot.profile.model, w);
  std::vector<std::size_t> toPlan;
  for (std::size_t k = 0; k < freshSpecs.size(); ++k)
    if (freshNeeded[k] != 0) toPlan.push_back(k);
  if (!toPlan.empty()) {
    const ParallelOutcome planned =
        runInParallel(toPlan.size(), o.jobs, "fresh plans", "found", [&](std::size_t k) {
          const auto& [scenario, seed] = freshSpecs[toPlan[k]];
          freshSlots[toPlan[k]] = planFresh(scenario, seed, o.freshIterations, robot);
          return freshSlots[toPlan[k]].planned;
        });
    if (!planned.failure.empty()) throw std::runtime_error("planning failed: " + planned.failure);
  }
  std::vector<std::string> inputs{o.robot, robot.profile.model};
  for (const StoredPlan& p : stored) inputs.push_back(p.path);
  checkOutputs(dir, inputs);  // refused before the first walk, not after the campaign
  JsonLinesWriter out((dir / "robustness.jsonl").string(), "--out", inputs);

  std::vector<std::once_flag> timingOnce(pushPlans.size());
  std::vector<PushTiming> timings(pushPlans.size());
  std::vector<nlohmann::json> records(runs.size());
  const ParallelOutcome done = runInParallel(
      runs.size(), o.jobs, "runs", "strict successes",
      [&](std::size_t k) {
        const RobustnessRun& r = runs[k];
        nlohmann::json j;
        if (r.sweep == "push") {
          const WalkablePlan& p = pushSlots[r.plan].walk;
          std::call_once(timingOnce[r.plan],
                         [&] { timings[r.plan] = pushTiming(p, robot, o.pushNth); });
          j = pushRecord(p, robot, pushCases()[r.point], timings[r.plan], o);
          j["plan_set"] = "stored";
        } else {
          const SweepPoint point = sweepPoints(r.sweep)[r.point];
          const PlanSlot& slot =
              r.plan < limited.size() ? storedSlots[r.plan] : freshSlots[r.plan - limited.size()];
          if (slot.planned) {
            pipeline::WalkLoopOptions loop = o.base;
            point.apply(loop);
            j = walkAndRecord(slot.walk, robot, loop);
          } else {
            j = {{"scenario", slot.walk.scenario},
                 {"seed", slot.walk.seed},
                 {"planned", false},
                 {"success", false}};
          }
          j["point"] = point.label;
          j["parameters"] = point.parameters;
          j["plan_set"] = slot.set;
          if (slot.set == "fresh") j["fresh_iterations"] = o.freshIterations;
        }
        j["sweep"] = r.sweep;
        j["run_index"] = r.index;
        j["shard"] = fmt::format("{}/{}", shard.index, shard.count);
        records[k] = j;
        out.write(j);
        return j.value("success", false);
      },
      [&](std::size_t k) { return fmt::format("run {} ({})", runs[k].index, runs[k].sweep); });
  if (!done.failure.empty()) throw std::runtime_error("a run failed: " + done.failure);
  writeOutputs(records, dir);
  std::cerr << fmt::format("{} runs (shard {}/{}), {} strict successes -> {}\n", runs.size(),
                           shard.index, shard.count, done.successes, dir.string());
  return kOk;
}

}  // namespace

std::function<int()> addBenchRobustness(CLI::App& bench) {
  auto o = std::make_shared<Options>();
  CLI::App* app = bench.add_subcommand(
      "robustness",
      "Robustness sweeps: friction, contacts, model error, sensing, variants, pushes");
  app->description(
      "Walks stored plans NAME_seedN.json of --plans in MuJoCo under sweeps of the physics and\n"
      "the model, one JSON line per run to OUT/robustness.jsonl, the tables to OUT/robustness.md\n"
      "and the survived push impulses to OUT/impulse.png. Sweeps (--sweep): friction (mu 1.0,\n"
      "0.8, 0.6, 0.5, 0.4), contact (the feet's solref/solimp: default, stiff, soft; impratio 1),\n"
      "model-error (seeds 1..5), sensing (ground truth or sensors and estimator), variants\n"
      "(armature x0.5, x2, heavy soles), push (4 directions x 3 phases of a single support on\n"
      "--push-plans: the largest 0.1 s push survived, by bisection). Split with --shard I/N, "
      "merge\n"
      "with --tables a.jsonl b.jsonl. docs/benchmarks-history.md, \"Robustness\".\n"
      "Example: wos bench robustness --sweep friction --limit 2 --jobs 2 --out runs/rob");
  app->add_option("--plans", o->plans,
                  "Directory of stored plans (default: data/plans/walks, or "
                  "$WOS_DATA_DIR/plans/walks)");
  app->add_option("--out", o->out, "Output directory")->capture_default_str();
  app->add_option("--jobs", o->jobs, "Parallel runs")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app->add_option("--shard", o->shard, "Run only the runs whose index mod N is I (I/N)")
      ->capture_default_str();
  app->add_option("--sweep", o->sweep,
                  "Sweeps, comma-separated: friction, contact, model-error, sensing, variants, "
                  "push, or all")
      ->capture_default_str();
  app->add_option("--limit", o->limit, "The first K plans of each scenario (0: all)")
      ->capture_default_str();
  app->add_option("--fresh", o->fresh,
                  "Also plan K fresh plans per scenario (seeds 101..; recommended planner "
                  "parameters, for --robot: its sole, body radii and planner keys) and run the "
                  "friction sweep on them")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app->add_option("--fresh-iterations", o->freshIterations,
                  "Planner iteration budget of a fresh plan")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  app->add_option("--push-plans", o->pushPlans,
                  "Plans of the push sweep (file names without .json, in --plans)")
      ->capture_default_str();
  app->add_option("--push-step", o->pushNth,
                  "Push the n-th step (on a plan with height changes: the first step up or down "
                  "from the n-th on)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app->add_option("--max-impulse", o->maxImpulse, "Top of the bisection's range [N s]")
      ->check(finite())
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  app->add_option("--resolution", o->resolution, "Bisection grid [N s]")
      ->check(finite())
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  app->add_option("--robot", o->robot,
                  "Robot profile (.yaml) or MJCF (default: data/robots/hrp4like.yaml)");
  addStabilizerOptions(*app, o->base);
  addSwingFeedbackOptions(*app, o->base);
  addLocalizationOption(*app, o->base);
  addStepAdjustmentOptions(*app, o->base);
  app->add_option("--tables", o->tables,
                  "Only rebuild robustness.md and impulse.png in --out from these JSON-lines files")
      ->check(CLI::ExistingFile);
  return [o]() {
    if (o->resolution > o->maxImpulse)
      throw InputError("command line", "--resolution", "must not exceed --max-impulse",
                       fmt::format("{}", o->resolution));
    return runRobustness(*o);
  };
}

}  // namespace wos::cli
