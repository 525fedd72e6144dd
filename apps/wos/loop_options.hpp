#pragma once
/// @file loop_options.hpp
/// Command-line options of the walk loop that `wos walk`, `wos bench walk` and
/// `wos bench robustness` share, declared once.

#include <CLI/CLI.hpp>

#include "wos/pipeline/walk_loop.hpp"

namespace wos::cli {

/// Adds --stabilizer and the stabiliser's switches and gains (docs/stabilizer.md) to `app`,
/// writing into `loop.stabilizer` and `loop.stabilizerSettings`.
void addStabilizerOptions(CLI::App& app, pipeline::WalkLoopOptions& loop);

/// Adds --swing-feedback, --swing-tilt-feedback and --swing-feedback-limit (the swing foot's
/// feedback on its measured pose, docs/simulation.md) to `app`, writing into `loop`.
void addSwingFeedbackOptions(CLI::App& app, pipeline::WalkLoopOptions& loop);

/// Adds --friction (WalkLoopOptions::frictionOverride) and --impratio (the contact's
/// ContactSettings::impratio; docs/simulation.md, "Contacts"), range-checked.
void addContactOptions(CLI::App& app, pipeline::WalkLoopOptions& loop);

/// Adds --localization-rate (WalkLoopOptions::localizationRate), range-checked.
void addLocalizationOption(CLI::App& app, pipeline::WalkLoopOptions& loop);

/// The options addStepAdjustmentOptions adds, to tell whether the user gave them.
struct StepAdjustmentOptions {
  CLI::Option* stepAdjustment = nullptr;  ///< --step-adjustment / --no-step-adjustment
  CLI::Option* supportTilt = nullptr;     ///< --support-tilt-compensation
};

/// Adds --step-adjustment / --no-step-adjustment and --support-tilt-compensation (off-line
/// walks; docs/simulation.md, "Step adjustment") to `app`, writing into `loop`.
StepAdjustmentOptions addStepAdjustmentOptions(CLI::App& app, pipeline::WalkLoopOptions& loop);

}  // namespace wos::cli
