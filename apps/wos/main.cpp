// The `wos` command line: one binary, one subcommand per task. See `wos --help`.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "wos/core/error.hpp"

namespace wos::cli {

std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

const CLI::Validator& finite() {
  static const CLI::Validator v(
      [](std::string& s) -> std::string {
        try {
          std::size_t used = 0;
          const double x = std::stod(s, &used);
          if (used != s.size()) return "not a number: " + s;
          if (!std::isfinite(x)) return "must be a finite number, got " + s;
        } catch (const std::exception&) {
          return "not a number: " + s;
        }
        return {};
      },
      "FINITE");
  return v;
}

}  // namespace wos::cli

int main(int argc, char** argv) {
  using namespace wos::cli;
  CLI::App app{
      "wos - humanoid motion generation in a world of stairs.\n"
      "Plans footsteps over horizontal patches at different heights (RRT*-like planner, weighted "
      "A*\n"
      "baseline), generates a 3D gait (IS-MPC) and walks an HRP-4-like humanoid in MuJoCo.\n\n"
      "Typical session:\n"
      "  wos show data/scenarios/rod.yaml -o rod.png        # look at a scenario\n"
      "  wos plan data/scenarios/rod.yaml -o plan.json --png plan.png\n"
      "Run `wos COMMAND --help` for the options of each command.",
      "wos"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "wos 0.1.0");
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Print debug messages on stderr");

  auto& commands = registry();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> actions;
  for (auto& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.summary);
    actions.emplace_back(sub, c.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kBadInput;
  }
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info);
  spdlog::set_pattern("[%^%l%$] %v");
  for (auto& [sub, action] : actions) {
    if (!sub->parsed()) continue;
    try {
      return action();
    } catch (const wos::InputError& e) {
      std::cerr << "error: " << e.what() << "\n";
      return kBadInput;
    } catch (const std::exception& e) {
      std::cerr << "internal error: " << e.what() << "\n";
      return kInternal;
    }
  }
  return kBadInput;
}
