// `wos gait PLAN.json -o gait.json [--png gait.png] [--scenario S.yaml]`: 3D IS-MPC gait
// generation over a whole footstep plan, and its picture.
#include <spdlog/spdlog.h>

#include <fmt/format.h>

#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "command.hpp"
#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"
#include "wos/core/yaml_reader.hpp"
#include "wos/gait/gait_generator.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos/viz/gait_figure.hpp"

namespace wos::cli {
namespace {

struct GaitRequest {
  std::string planPath;
  std::string outputPath;
  std::string pngPath;       ///< picture (.png or .svg); empty: none
  std::string scenarioPath;  ///< map under the picture's top view; empty: a blank plane
  gait::GaitParams params;
  double boxSize = 0.05;
};

nlohmann::json vec(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

int runGait(const GaitRequest& req) {
  // Check the picture's arguments before the gait runs.
  if (!req.pngPath.empty()) viz::pictureFormatOf(req.pngPath);
  checkOutputPaths({{"-o", req.outputPath}, {"--png", req.pngPath}},
                   {req.planPath, req.scenarioPath});
  OutputFile output(req.outputPath, "-o");
  if (!req.scenarioPath.empty() && req.pngPath.empty())
    throw InputError(req.scenarioPath, "--scenario", "only used for the picture: give --png too");
  std::optional<Scenario> scenario;
  std::optional<ElevationMap> map;
  if (!req.scenarioPath.empty()) {
    scenario = loadScenario(req.scenarioPath);
    map = buildElevationMap(*scenario);
  }
  nlohmann::json doc;
  const FootstepPlan plan = planning::loadPlanFile(req.planPath, &doc);
  gait::GaitParams params = req.params;
  params.boxSize = Vec3::Constant(req.boxSize);
  if (doc.contains("footprint") && doc["footprint"].is_object()) {
    params.footprint.length = doc["footprint"].value("length", params.footprint.length);
    params.footprint.width = doc["footprint"].value("width", params.footprint.width);
  }
  if (const std::string err = params.validate(); !err.empty())
    throw InputError(req.planPath, "parameters", err);
  if (const std::string err = plan.validate(); !err.empty())
    throw InputError(req.planPath, "footsteps", err);

  gait::GaitGenerator gen(plan, params);
  viz::GaitRecord record;
  const bool picture = !req.pngPath.empty();
  nlohmann::json t = nlohmann::json::array(), com = t, comVel = t, comAcc = t, zmp = t, zmpVel = t,
                 boxCenter = t, boxYaw = t, swing = t, iters = t, active = t, solveTime = t,
                 status = t;
  int failures = 0;
  while (!gen.finished()) {
    const gait::GaitSample& s = gen.step();
    if (picture) record.samples.push_back(s);
    t.push_back(s.t);
    com.push_back(vec(s.com));
    comVel.push_back(vec(s.comVel));
    comAcc.push_back(vec(s.comAcc));
    zmp.push_back(vec(s.zmp));
    zmpVel.push_back(vec(s.zmpVel));
    boxCenter.push_back(vec(s.box.center));
    boxYaw.push_back(s.box.yaw);
    swing.push_back({{"foot", std::string(toString(s.swingFoot))},
                     {"position", vec(s.swing.position)},
                     {"theta", s.swing.theta},
                     {"velocity", vec(s.swing.velocity)},
                     {"theta_rate", s.swing.thetaRate},
                     {"single_support", s.singleSupport}});
    iters.push_back(s.qpIterations);
    active.push_back(s.qpActive);
    solveTime.push_back(s.qpSolveTime);
    status.push_back(qp::toString(s.qpStatus));
    failures += s.qpStatus != qp::QpStatus::Optimal;
  }
  const gait::ZmpVelocityBound b = gait::proposition2Bound(params);
  nlohmann::json out;
  out["plan"] = req.planPath;
  out["params"] = {
      {"eta", params.eta},
      {"delta", params.delta},
      {"C", params.horizon},
      {"beta", params.beta},
      {"box_size", vec(params.boxSize)},
      {"v_max", gen.zmpVelocityLimit()},
      {"v_max_prop2", {{"x", b.vx}, {"y", b.vy}}},
      {"footprint", {{"length", params.footprint.length}, {"width", params.footprint.width}}},
      {"first_step_time", gen.firstStepTime()},
      {"rest_time", gen.restTime()}};
  out["t"] = t;
  out["com"] = com;
  out["com_vel"] = comVel;
  out["com_acc"] = comAcc;
  out["zmp"] = zmp;
  out["zmp_vel"] = zmpVel;
  out["box_center"] = boxCenter;
  out["box_yaw"] = boxYaw;
  out["swing_foot"] = swing;
  out["qp"] = {{"status", status},
               {"iterations", iters},
               {"active", active},
               {"solve_time_s", solveTime},
               {"failures", failures}};
  output.stream() << out.dump() << '\n';
  output.commit();
  spdlog::info("{}: {} samples over {:.2f} s, v_max {:.3f} m/s, {} QP failures -> {}", req.planPath,
               t.size(), gen.time(), gen.zmpVelocityLimit(), failures, req.outputPath);
  if (picture) {
    record.plan = plan;
    record.params = params;
    record.firstStepTime = gen.firstStepTime();
    viz::GaitFigureOptions fo;
    fo.subtitle = fmt::format("{}: {} steps, {:.1f} s; v_max {:.2f} m/s, box {:g} cm, beta {:g}{}",
                              req.planPath, plan.stepCount(), gen.time(), gen.zmpVelocityLimit(),
                              100.0 * req.boxSize, params.beta,
                              failures > 0 ? fmt::format(", {} QP failures", failures) : "");
    const viz::Figure fig =
        viz::paintGait(record, fo, scenario ? &*scenario : nullptr, map ? &*map : nullptr);
    fig.save(req.pngPath);
    spdlog::info("wrote {} ({} x {} px)", req.pngPath, fig.width(), fig.height());
  }
  return failures == 0 ? static_cast<int>(kOk) : static_cast<int>(kNoSolution);
}

std::function<int()> setupGait(CLI::App& app) {
  auto req = std::make_shared<GaitRequest>();
  app.footer(
      "\n3D IS-MPC gait generation (paper Sec. 3.3) over a whole footstep plan: every 10 ms a QP\n"
      "with the stability constraint, the ZMP velocity bound v_max of Proposition 2 and the\n"
      "moving box is solved; the robot starts at rest over the initial stance and ends at rest\n"
      "over the final one. gait.json holds params (eta, delta, C, box size, v_max, footprint)\n"
      "and equal-length arrays t, com, com_vel, com_acc, zmp, zmp_vel, box_center, box_yaw\n"
      "(vectors [x, y, z]), swing_foot, and the QP statistics per step. docs/gait.md explains.\n"
      "Exit code 0, or 2 if some QP was not solved.\n\n"
      "--png draws the gait: panels x(t), y(t), z(t) with the CoM, the ZMP and the moving box\n"
      "as a band (in x and y its axis-aligned extent in world axes), step starts as numbered\n"
      "dashed lines and single support shaded; and a top view with the footsteps and the CoM\n"
      "and ZMP paths over the map of --scenario (else over a blank plane).\n\n"
      "Examples:\n"
      "  wos plan data/scenarios/rod.yaml -o plan.json && wos gait plan.json -o gait.json\n"
      "  wos gait plan.json --box 0.04 --beta 500 -o gait.json\n"
      "  wos gait plan.json -o gait.json --png gait.png --scenario data/scenarios/rod.yaml");
  app.add_option("plan", req->planPath, "Footstep plan (plan.json of `wos plan`)")->required();
  app.add_option("-o,--output", req->outputPath, "Output gait.json")->required();
  app.add_option("--png", req->pngPath,
                 "Also draw the gait to FILE.png (raster) or FILE.svg (vector)");
  app.add_option("--scenario", req->scenarioPath,
                 "Scenario (YAML) whose map lies under the picture's top view");
  app.add_option("--eta", req->params.eta, "eta of the model [1/s]")
      ->check(finite())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--beta", req->params.beta, "Weight of the ZMP-to-box-centre cost")
      ->check(finite())
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--box", req->boxSize, "Moving-box size d~ along x, y and z [m]")
      ->check(finite())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--horizon", req->params.horizon, "Control horizon C [steps]")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--settle", req->params.settleDuration, "Time at rest after the plan [s]")
      ->check(finite())
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  return [req]() {
    try {
      return runGait(*req);
    } catch (const InputError& e) {
      spdlog::error("{}", e.what());
      return static_cast<int>(kBadInput);
    }
  };
}

const Register reg{
    {"gait", "Generate the IS-MPC gait (CoM, ZMP, swing foot) for a footstep plan", setupGait, 40}};

}  // namespace
}  // namespace wos::cli
