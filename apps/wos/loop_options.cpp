#include "loop_options.hpp"

#include "command.hpp"

namespace wos::cli {

void addStabilizerOptions(CLI::App& app, pipeline::WalkLoopOptions& loop) {
  control::StabilizerSettings& s = loop.stabilizerSettings;
  app.add_flag("--stabilizer,!--no-stabilizer", loop.stabilizer,
               "The stabiliser on measured forces (DCM feedback to a desired ZMP, ankle "
               "admittance on each sole's CoP, foot force difference control; docs/stabilizer.md; "
               "on by default)");
  app.add_flag("--stabilizer-dcm-feedback,!--no-stabilizer-dcm-feedback", s.enableDcmFeedback,
               "With --stabilizer: its own DCM feedback to the desired ZMP (off: it tracks the "
               "ZMP reference's CoPs and forces only; the loop's CoM-shift DCM feedback stays)");
  app.add_option_function<double>(
         "--ankle-admittance",
         [&s](double a) { s.ankleRollAdmittance = s.anklePitchAdmittance = a; },
         "With --stabilizer: the ankle admittance A of roll and pitch; each sole's CoP error "
         "times A is its ankle offset's rate [rad/(N m s)]")
      ->check(finite())
      ->check(CLI::Range(0.0, 0.1))
      ->default_str(std::to_string(s.ankleRollAdmittance));
  app.add_option("--force-difference-admittance", s.forceDifferenceAdmittance,
                 "With --stabilizer: the foot force difference control's admittance in double "
                 "support [m/(N s)]")
      ->check(finite())
      ->check(CLI::Range(0.0, 0.01))
      ->capture_default_str();
}

void addSwingFeedbackOptions(CLI::App& app, pipeline::WalkLoopOptions& loop) {
  app.add_option("--swing-feedback", loop.swingFeedbackGain,
                 "Gain of the swing-foot feedback (measured sole against its reference; 0: off)")
      ->check(finite())
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--swing-tilt-feedback", loop.swingTiltFeedbackGain,
                 "Gain of the swing sole's tilt feedback (the servos' deflection of its roll and "
                 "pitch, measured, tilts the model's target the other way; 0: off)")
      ->check(finite())
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--swing-feedback-limit", loop.swingFeedbackLimit,
                 "Bound on the swing-foot feedback's target shift [m]")
      ->check(finite())
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
}

void addContactOptions(CLI::App& app, pipeline::WalkLoopOptions& loop) {
  app.add_option("--friction", loop.frictionOverride,
                 "Coulomb friction coefficient of the feet on the ground (default: the "
                 "scenario's 'friction', else 0.7)")
      ->check(finite())
      ->check(CLI::Range(0.01, 5.0));
  app.add_option("--impratio", loop.contact.impratio,
                 "MuJoCo's impratio for every contact: how much harder friction is than the "
                 "normal contact (1: MuJoCo's default, soft friction that lets a loaded sole "
                 "creep; docs/simulation.md, \"Contacts\")")
      ->check(finite())
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
}

void addLocalizationOption(CLI::App& app, pipeline::WalkLoopOptions& loop) {
  app.add_option("--localization-rate", loop.localizationRate,
                 "Off-line: localization fixes of the head camera's world pose per second (the "
                 "paper's A3; the simulator's pose); each touch-down takes the leg odometry's "
                 "drift they measure out of the state estimate (0: none, the plan is walked in "
                 "the drifting odometry frame) [1/s]")
      ->check(finite())
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
}

StepAdjustmentOptions addStepAdjustmentOptions(CLI::App& app, pipeline::WalkLoopOptions& loop) {
  StepAdjustmentOptions o;
  o.stepAdjustment = app.add_flag(
      "--step-adjustment,!--no-step-adjustment", loop.stepAdjustment,
      "Step adjustment (on by default off-line; off on-line): a DCM error beyond the "
      "ankle's reach in single support moves the landing footstep (within reach, on its "
      "own patch) and brings its touch-down forward, or, for what no landing takes, puts "
      "the touch-down off, in the swing and in IS-MPC (docs/simulation.md, \"Step "
      "adjustment\")");
  app.add_option("--step-adjustment-max-delay", loop.stepAdjustmentSettings.maxDelay,
                 "Step adjustment: the most a step's touch-down is put off for a DCM error "
                 "towards the support foot's outer side, where no landing can go (0: never) [s]")
      ->check(finite())
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  o.supportTilt =
      app.add_option(
             "--support-tilt-compensation", loop.supportTiltCompensation,
             "Off-line: the swing target turns by the support sole's estimated tilt beyond "
             "--support-tilt-deadband, so that the swing foot reaches the ground (or a moved "
             "landing) while the support foot rolls on an edge (0: off; 1: all of it)")
          ->check(finite())
          ->check(CLI::Range(0.0, 2.0))
          ->capture_default_str();
  return o;
}

}  // namespace wos::cli
