// `wos walk`: plan, generate the gait, walk it in MuJoCo, write the run directory.
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "command.hpp"
#include "loop_options.hpp"
#include "wos/core/error.hpp"
#include "wos/pipeline/online_walk.hpp"
#include "wos/pipeline/walk.hpp"
#include "wos/planning/planner_factory.hpp"

namespace wos::cli {
namespace {

// "T,FX,FY,DURATION" -> a push; InputError naming --push and the value otherwise.
pipeline::Push parsePush(const std::string& text) {
  std::vector<double> v;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string field = text.substr(at, comma - at);
    char* end = nullptr;
    const double x = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(x)) {
      throw InputError("command line", "--push", "expected four finite numbers T,FX,FY,DURATION",
                       text);
    }
    v.push_back(x);
    at = comma + 1;
  }
  if (v.size() != 4)
    throw InputError("command line", "--push", "expected four numbers T,FX,FY,DURATION", text);
  if (v[0] < 0.0) throw InputError("command line", "--push", "the start time must be >= 0 s", text);
  if (!(v[3] > 0.0 && v[3] <= 10.0))
    throw InputError("command line", "--push", "the duration must lie in (0, 10] s", text);
  if (std::hypot(v[1], v[2]) > 5000.0)
    throw InputError("command line", "--push", "the force must be <= 5000 N", text);
  pipeline::Push p;
  p.start = v[0];
  p.force = Vec3(v[1], v[2], 0.0);
  p.duration = v[3];
  return p;
}

std::function<int()> setupWalk(CLI::App& app) {
  auto req = std::make_shared<pipeline::WalkRequest>();
  app.footer(
      "\nThe off-line pipeline of the paper (Sec. 3): the RRT* footstep planner finds a plan to\n"
      "the goal within the budget, IS-MPC turns it into CoM and swing-foot references every\n"
      "10 ms, the whole-body kinematic controller turns those into joint commands every 2 ms,\n"
      "and the HRP-4-like robot walks them in MuJoCo (physics every 2 ms, joint PD servos).\n"
      "RUN_DIR receives summary.json (success, reached_goal, fell, steps_taken, sim_time_s,\n"
      "wall_time_s, real_time_factor, max_friction_ratio, max_com_tracking_error_m, ...),\n"
      "log.csv (references and measurements per 10 ms), footsteps.json (planned and measured),\n"
      "walk.png (top view), snapshot_*.png and walk.mp4 (offscreen MuJoCo rendering).\n"
      "success means: the goal reached, no fall, and a good walk under the strict definition\n"
      "(summary.json 'quality': no flight, stance slip, peak foot force, friction ratio p99,\n"
      "riser contact, applied torque and joint speed within limits; docs/simulation.md).\n"
      "Exit code 0 if the walk succeeded, 2 if there was no plan, the robot fell or the walk\n"
      "failed the strict definition (its failures are printed).\n\n"
      "Examples:\n"
      "  wos walk data/scenarios/rod.yaml -o runs/rod\n"
      "  wos walk data/scenarios/ditch.yaml --criterion height --budget 5 --seed 3 -o runs/ditch\n"
      "  wos walk data/scenarios/rod.yaml --no-video --snapshots 0 -o runs/rod-fast\n"
      "  wos walk data/scenarios/rod.yaml --plan data/plans/walks/rod_seed5.json -o "
      "runs/rod-stored\n"
      "  wos walk data/scenarios/corridor.yaml --online -o runs/corridor-online\n"
      "  wos walk data/scenarios/maze.yaml --online --localization drift --iterations-per-step "
      "3000 -o runs/maze-online");
  app.add_option("scenario", req->scenarioPath,
                 "Scenario file (YAML), or a bundled name (rod, ...)")
      ->required();
  app.add_option("-o,--output", req->runDirectory, "Run directory to create")->required();
  app.add_option("--criterion", req->criterion, "Planner criterion")
      ->check(CLI::IsMember({"steps", "height", "clearance"}))
      ->capture_default_str();
  app.add_option("--budget", req->budget, "Planner time budget [s]")
      ->check(finite())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-budget", req->maxBudget,
                 "Without a plan at the budget, plan on until the first one, up to this long [s] "
                 "(at most an hour: an unreachable goal must not hang the run)")
      ->check(finite())
      ->check(CLI::Range(1e-3, 3600.0))
      ->capture_default_str();
  CLI::Option* paramsOption =
      app.add_option(
             "--params", req->plannerParams,
             "Planner parameters: 'recommended' (our measured extensions), 'paper' (Sec. "
             "3.2.4) or a YAML file (off-line; on-line: the paper's with foothold_adjust=1, "
             "changed by --set)")
          ->capture_default_str();
  app.add_option("--iterations", req->iterations,
                 "Planner iteration budget instead of time (deterministic plans)");
  app.add_option("--seed", req->seed, "Planner random seed")->capture_default_str();
  app.add_option("--plan", req->planPath,
                 "Walk this stored plan.json (from wos plan) instead of planning");
  app.add_option("--body-radius", req->bodyRadius,
                 "Planner's body-cylinder radius r_b for this robot [m] (<= 0: the paper's; "
                 "default: the robot profile's body.radius)")
      ->check(finite())
      ->each([req](const std::string&) { req->robotBodyModel = false; })
      ->capture_default_str();
  app.add_option("--support-body-radius", req->supportBodyRadius,
                 "Planner's support body disc r_s about each landing for this robot [m] (the "
                 "torso over the support foot; <= 0: off, as in the paper; default: the robot "
                 "profile's body.support_radius)")
      ->check(finite())
      ->each([req](const std::string&) { req->robotBodyModel = false; })
      ->capture_default_str();
  app.add_option("--footprint-margin", req->footprintMargin,
                 "Off-line planner's enlarged footprint (R1, R3) for the plan to be walked [m] "
                 "(< 0: wos plan's default, 0; on-line: --set footprint_margin=...)")
      ->check(finite())
      ->capture_default_str();
  addContactOptions(app, req->loop);
  app.add_option("--armature-scale", req->loop.armatureScale,
                 "Scale of the robot model's joint armatures (rotor inertias; robustness checks)")
      ->check(finite())
      ->check(CLI::Range(0.01, 100.0))
      ->capture_default_str();
  app.add_option("--model-error", req->loop.modelErrorSeed,
                 "Perturb the simulated robot's link masses (+-10 %) and centres of mass (up to "
                 "1 cm) with this seed; the controller keeps the nominal model (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--ground-truth-state", req->loop.groundTruthState,
               "The controller reads the simulator's exact state and contact forces (default: what "
               "a robot sees: noisy IMU, encoders and foot force/torque sensors, contact "
               "detection, a kinematic-inertial floating-base estimator; docs/sensing.md, \"In "
               "the loop\")");
  app.add_option("--sensor-seed", req->loop.sensors.seed,
                 "Seed of the simulated sensors' noise and biases")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag_callback(
      "--no-sensor-noise", [req] { req->loop.sensors.noise = sim::SensorNoise::none(); },
      "The estimator's sensors without noise, bias or quantisation (isolates the estimator)");
  app.add_flag("--contact-switch", req->loop.contactSwitch,
               "Touch-downs follow the contact detected from the foot forces: a late one is "
               "waited for and lowered onto (default: the clock; docs/simulation.md)");
  app.add_option("--early-touchdown-window", req->loop.earlyTouchdownWindow,
                 "With --contact-switch, the end fraction of single support in which a detected "
                 "contact ends the step early (0: never)")
      ->check(finite())
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  app.add_flag("--heavy-soles", req->loop.heavySoles,
               "Simulated robot only: foot links of 1 kg and 1 kg m^2 inertia, no joint armature "
               "(the controller keeps the nominal model)");
  auto pushes = std::make_shared<std::vector<std::string>>();
  app.add_option("--push", *pushes,
                 "A push on the waist, T,FX,FY,DURATION (start [s], force [N] in the world's x and "
                 "y, duration [s]); repeatable. Example: --push 5.2,0,60,0.1 (6 N s to the left)");
  const StepAdjustmentOptions stepAdjustment = addStepAdjustmentOptions(app, req->loop);
  app.add_option("--step-adjustment-trigger", req->loop.stepAdjustmentSettings.trigger,
                 "Step adjustment: the DCM error beyond the ankle's reach that moves a "
                 "landing [m]")
      ->check(finite())
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--step-adjustment-min-remaining", req->loop.stepAdjustmentSettings.minRemaining,
                 "Step adjustment: no new landing move once the single support has less than "
                 "this left [s]")
      ->check(finite())
      ->check(CLI::Range(0.0, 5.0))
      ->capture_default_str();
  app.add_option("--step-adjustment-ankle-share", req->loop.stepAdjustmentSettings.ankleShare,
                 "Fraction of the CoP's reach in the sole left to the ankle before a landing moves")
      ->check(finite())
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--robot", req->robotPath,
                 "Robot profile (.yaml: the model file and which joint, site and geom is which; "
                 "docs/robot.md, \"Bring your robot\") or a bare MJCF that follows the hrp4like "
                 "naming (default: data/robots/hrp4like.yaml)");
  app.add_option("--snapshots", req->snapshots, "Number of offscreen snapshots")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  app.add_flag("!--no-video", req->video, "Do not render the MP4");
  app.add_flag("!--no-smooth-swing", req->loop.smoothSwing,
               "Execute the swings with the plan's apex shapes instead of the smooth minimum-jerk "
               "clearance profiles (docs/simulation.md)");
  app.add_option("--swing-speed", req->loop.swingLimits.maxSpeed,
                 "Smooth swing profiles: largest vertical sole speed [m/s]")
      ->check(finite())
      ->check(CLI::Range(0.05, 5.0))
      ->capture_default_str();
  app.add_option("--touchdown-speed", req->loop.swingLimits.touchdownSpeed,
                 "Smooth swing profiles: descent speed at touch-down [m/s]")
      ->check(finite())
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  app.add_option("--landing-lift-ramp", req->loop.swingLimits.landingLiftRamp,
                 "Smooth swing profiles: the minimum lift h_min tapers to 0 over this much of the "
                 "toe's travel before the landing [m] (0: held until the final descent; shorter "
                 "single supports, measured to slip more: docs/simulation.md)")
      ->check(finite())
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  app.add_option("--max-single-support", req->loop.maxSingleSupport,
                 "Longest single support the swing retiming may give a step [s]")
      ->check(finite())
      ->check(CLI::Range(0.1, 5.0))
      ->capture_default_str();
  app.add_flag("--no-zmp-compensation{false}", req->loop.multibodyZmpCompensation,
               "Walk IS-MPC's point-mass CoM reference as it is (no multi-body ZMP compensation; "
               "docs/simulation.md)");
  app.add_option("--compensation-iterations", req->loop.compensationIterations,
                 "Roll-outs of the multi-body ZMP compensation")
      ->check(CLI::Range(1, 10))
      ->capture_default_str();
  app.add_option("--eta", req->gait.eta,
                 "eta of the 3D IS-MPC model [1/s]; g / eta^2 is the CoM height over the ZMP")
      ->check(finite())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--com-height-weight", req->loop.ik.comHeightWeight,
                 "Level-2 weight of the CoM height in the whole-body IK (0: level 1)")
      ->check(finite())
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--swing-tilt-weight", req->loop.ik.swingTiltWeight,
                 "Level-2 weight of the swing sole's roll and pitch in the whole-body IK (0: "
                 "level 1, the sole held flat whatever the ankle's range)")
      ->check(finite())
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  addSwingFeedbackOptions(app, req->loop);
  addLocalizationOption(app, req->loop);
  app.add_option("--support-tilt-deadband", req->loop.supportTiltDeadband,
                 "Support sole tilt left uncompensated [rad]")
      ->check(finite())
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--joint-rate-fraction", req->loop.jointRateFraction,
                 "The kinematic controller holds every joint within this fraction of its speed "
                 "limit")
      ->check(finite())
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  app.add_option("--retime-iterations", req->loop.retimeIterations,
                 "Rounds of the joint-speed retiming before walking (0: none)")
      ->check(CLI::Range(0, 10))
      ->capture_default_str();
  addStabilizerOptions(app, req->loop);
  app.add_flag("--foot-damping", req->loop.footDamping,
               "Foot damping control of the ankles (experimental, with --no-stabilizer; "
               "docs/simulation.md)");
  app.add_option("--roll-damping", req->loop.footDampingSettings.rollDamping,
                 "Foot damping D of the ankle roll [N m s/rad]")
      ->check(finite())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--level-gain", req->loop.footDampingSettings.levelGain,
                 "Foot damping: levelling gain of a sole in the air [1/s]")
      ->check(finite())
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--pitch-damping", req->loop.footDampingSettings.pitchDamping,
                 "Foot damping D of the ankle pitch [N m s/rad]")
      ->check(finite())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  // The on-line case (paper Sec. 4, Fig. 14; docs/online.md).
  auto online = std::make_shared<pipeline::OnlineRequest>();
  auto onlineFlag = std::make_shared<bool>(false);
  auto localization = std::make_shared<std::string>("truth");
  app.add_flag("--online", *onlineFlag,
               "On-line case: map with the head camera while walking, replan every step with the "
               "sensor-based planner (budget T_ss + T_ds); adds map.png and planner.csv");
  app.add_option("--localization", *localization,
                 "On-line: camera pose estimate, ground truth or with drift and noise")
      ->check(CLI::IsMember({"truth", "drift"}))
      ->capture_default_str();
  app.add_option("--iterations-per-step", online->online.iterationsPerStep,
                 "On-line: ExpandTree iterations per invocation instead of the wall-time budget "
                 "(deterministic)");
  app.add_option("--snapshot-period", online->snapshotPeriod,
                 "On-line: simulated time between snapshots [s]")
      ->check(finite())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-sim-time", online->online.maxSimTime,
                 "On-line: give up after this much simulated time [s]")
      ->check(finite())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  auto sets = std::make_shared<std::vector<std::string>>();
  app.add_option(
      "--set", *sets,
      "On-line: override one planner parameter, KEY=VALUE (repeatable; wos plan's keys)");
  app.add_flag("!--no-depth-noise", online->online.depthNoise,
               "On-line: noise-free depth images (the structured-light noise is on by default)");
  app.add_flag("!--no-gaze", online->online.gaze,
               "On-line: keep the neck still instead of looking at the subgoal (Sec. 4.4)");
  app.add_flag(
      "!--no-relocalize", online->online.relocalize,
      "On-line: walk the plans in the leg odometry's own frame instead of correcting its "
      "drift with the localization at every touch-down (no drift with --ground-truth-state)");
  app.add_option("--stop-planning-cap", online->online.stopPlanningCap,
                 "On-line: wall-time cap of the unlimited planning at a Fig. 17 stop [s]")
      ->check(finite())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [req, online, onlineFlag, localization, sets, pushes, stepAdjustment, paramsOption]() {
    try {
      req->scenarioPath = planning::resolveScenario(req->scenarioPath);  // a path or a name
      for (const std::string& text : *pushes) req->loop.pushes.push_back(parsePush(text));
      if (req->loop.footDamping && req->loop.stabilizer)
        throw InputError("command line", "--foot-damping",
                         "acts on the ankles the stabiliser drives: add --no-stabilizer", "");
    } catch (const InputError& e) {
      spdlog::error("{}", e.what());
      return static_cast<int>(kBadInput);
    }
    req->warn = [](const std::string& w) { spdlog::warn("{}", w); };
    if (*onlineFlag) {
      if (stepAdjustment.stepAdjustment->count() > 0 || stepAdjustment.supportTilt->count() > 0)
        spdlog::warn(
            "--step-adjustment and --support-tilt-compensation are ignored on-line: the on-line "
            "walk has no map of footholds for step adjustment (docs/simulation.md, \"Step "
            "adjustment\")");
      if (paramsOption->count() > 0)
        spdlog::warn(
            "--params is ignored on-line: the on-line planner has the paper's parameters with "
            "foothold_adjust=1 (docs/online.md); change them with --set KEY=VALUE");
      try {
        for (const std::string& kv : *sets) {
          const auto eq = kv.find('=');
          if (eq == std::string::npos) throw InputError("--set", kv, "expected KEY=VALUE");
          online->online.planner.set(kv.substr(0, eq), kv.substr(eq + 1));
        }
        online->walk = *req;
        online->online.driftingLocalization = *localization == "drift";
        online->online.progress = true;
        pipeline::OnlineReport report;
        const pipeline::WalkSummary s = pipeline::runOnlineWalk(*online, &report);
        spdlog::info(
            "{} (on-line): {} ({}; {} steps taken, {} planner invocations, {} stops, {:.1f} s "
            "simulated, real-time factor {:.2f}){}",
            req->scenarioPath, s.success ? "success" : "failure", report.endReason, s.stepsTaken,
            report.invocations.size(), report.stops, s.simTime, s.realTimeFactor,
            s.fell ? ": fell, " + s.fallReason : "");
        return s.success ? static_cast<int>(kOk) : static_cast<int>(kNoSolution);
      } catch (const InputError& e) {
        spdlog::error("{}", e.what());
        return static_cast<int>(kBadInput);
      }
    }
    try {
      const pipeline::WalkSummary s = pipeline::runWalk(*req);
      if (!s.planned) {
        spdlog::error("no footstep plan reaches the goal: {}", s.fallReason);
        return static_cast<int>(kNoSolution);
      }
      spdlog::info(
          "{}: {} ({} of {} steps, {:.1f} s simulated, real-time factor {:.1f}, "
          "friction ratio peak {:.3f}, CoM error peak {:.3f} m){}",
          req->scenarioPath, s.success ? "success" : "failure", s.stepsTaken, s.stepsPlanned,
          s.simTime, s.realTimeFactor, s.maxFrictionRatio, s.maxComTrackingError,
          s.fell ? ": fell, " + s.fallReason : "");
      for (const std::string& f : s.quality.failures) spdlog::info("  not a good walk: {}", f);
      return s.success ? static_cast<int>(kOk) : static_cast<int>(kNoSolution);
    } catch (const InputError& e) {
      spdlog::error("{}", e.what());
      return static_cast<int>(kBadInput);
    }
  };
}

const Register reg{
    {"walk", "Plan, generate the gait and walk it in MuJoCo (off-line case)", setupWalk, 50}};

}  // namespace
}  // namespace wos::cli
