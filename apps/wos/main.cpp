// The `wos` command line: one binary, one subcommand per task. See `wos --help`.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "command.hpp"
#include "wos/core/data_directory.hpp"
#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"

namespace wos::cli {

std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

namespace {

std::string finiteNumber(std::string& s) {
  try {
    std::size_t used = 0;
    const double x = std::stod(s, &used);
    if (used != s.size()) return "not a number: " + s;
    if (!std::isfinite(x)) return "must be a finite number, got " + s;
  } catch (const std::exception&) {
    return "not a number: " + s;
  }
  return {};
}

}  // namespace

const CLI::Validator& finite() {
  static const CLI::Validator v(finiteNumber, "FINITE");
  return v;
}

namespace {

// An integer as written: digits with an optional sign (no wrap-around of "-1" into 2^64 - 1, no
// saturation of a 23-digit number), within the range of the option's type.
const CLI::Validator& exactInteger(bool isUnsigned) {
  static const auto make = [](bool u) {
    return CLI::Validator(
        [u](std::string& s) -> std::string {
          const char* b = s.data();
          const char* e = b + s.size();
          std::from_chars_result r{};
          if (u) {
            if (!s.empty() && s[0] == '-') return "must not be negative, got " + s;
            std::uint64_t v = 0;
            r = std::from_chars(b + (!s.empty() && s[0] == '+'), e, v);
          } else {
            std::int64_t v = 0;
            r = std::from_chars(b + (!s.empty() && s[0] == '+'), e, v);
          }
          if (r.ec == std::errc::result_out_of_range) return "integer out of range: " + s;
          if (r.ec != std::errc() || r.ptr != e) return "not an integer: " + s;
          return {};
        },
        "");  // the type name says it
  };
  static const CLI::Validator signedV = make(false), unsignedV = make(true);
  return isUnsigned ? unsignedV : signedV;
}

// The one checked-number layer of the command line: every option bound to a number, in every
// subcommand, takes only finite numbers (FLOAT) or exact integers in its type's range (INT,
// UINT). Ranges of meaning are each option's own checks.
void checkNumbers(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    const std::string type = o->get_type_name();
    const std::string base = type.substr(0, type.find(':'));
    static const CLI::Validator finiteQuiet(finiteNumber, "");
    if (base == "FLOAT") o->check(finiteQuiet);
    if (base == "INT") o->check(exactInteger(false));
    if (base == "UINT") o->check(exactInteger(true));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) checkNumbers(*sub);
}

}  // namespace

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
      "  wos walk rod -o run && wos view run                 # walk it, replay it in 3D\n"
      "Run `wos COMMAND --help` for the options of each command.",
      "wos"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "wos 0.1.0 (data: " + wos::dataDirectory() + ")");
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
  checkNumbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kBadInput;
  }
  // Messages, errors among them, go to stderr; stdout holds only a command's results.
  spdlog::set_default_logger(spdlog::stderr_color_mt("wos"));
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info);
  spdlog::set_pattern("[%^%l%$] %v");
  wos::removeTemporaryOutputsOnSignals();  // a Ctrl-C leaves no .wos-tmp-XXXXXX behind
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
