#pragma once
/// @file command.hpp
/// Subcommand registry of the `wos` binary: each apps/wos/cmd_*.cpp registers one subcommand.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace wos::cli {

/// Exit codes shared by every subcommand.
enum ExitCode : int {
  kOk = 0,          ///< success
  kBadInput = 1,    ///< bad arguments, malformed file, invalid value
  kNoSolution = 2,  ///< the problem is well posed but unsolved (e.g. goal unreachable in budget)
  kInternal = 3,    ///< unexpected failure
};

/// A subcommand: `setup` adds options to its CLI11 subcommand and returns the action to run.
struct Command {
  std::string name;                                      ///< subcommand name, e.g. "show"
  std::string summary;                                   ///< one line for `wos --help`
  std::function<std::function<int()>(CLI::App&)> setup;  ///< adds options, returns the action
  int order = 100;                                       ///< position in `wos --help`
};

/// All registered subcommands.
std::vector<Command>& registry();

/// Registers a subcommand at static-initialisation time.
struct Register {
  /// Adds `c` to the registry.
  explicit Register(Command c) { registry().push_back(std::move(c)); }
};

/// A CLI11 validator that accepts only finite numbers (rejects nan and inf).
const CLI::Validator& finite();

}  // namespace wos::cli
