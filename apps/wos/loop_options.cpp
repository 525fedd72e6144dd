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

}  // namespace wos::cli
