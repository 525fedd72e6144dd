// `wos view`: an interactive 3D replay of a run directory or a plan, one HTML file (issue 17).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "command.hpp"
#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"
#include "wos/pipeline/replay.hpp"
#include "wos/planning/planner_factory.hpp"

namespace wos::cli {
namespace {

namespace fs = std::filesystem;

/// Options of `wos view`.
struct ViewOptions {
  std::string input;     ///< a run directory of `wos walk`, or a plan.json
  std::string scenario;  ///< the plan's scenario (file or bundled name)
  std::string output;    ///< the replay page
  bool tree = false;     ///< draw the plan's RRT* tree (a plan written with `wos plan --tree`)
};

std::function<int()> setupView(CLI::App& app) {
  auto o = std::make_shared<ViewOptions>();
  app.footer(
      "\nWrites one self-contained HTML page that opens from the file system (no server, nothing\n"
      "fetched): the world as the simulator built it, the robot drawn from its MJCF's own shapes\n"
      "and posed from the run's trajectory.csv (50 Hz), the planned footsteps and where the feet\n"
      "landed, the swing paths, the CoM, IS-MPC's ZMP reference and moving box, the measured ZMP,\n"
      "and each sole's ground reaction force as an arrow at its centre of pressure (1 m per kN).\n"
      "On-line runs add the elevation map and the plan of each planner invocation (replans.json)\n"
      "and the invocations on the timeline. In the page: play / pause (space), speed, follow or\n"
      "orbit camera (drag to turn, wheel to zoom, right-drag to pan), layers on and off, the\n"
      "timeline (lift-offs, touch-downs, replans, stops, the fall or the goal) to scrub, a click\n"
      "on a footstep shows its data.\n"
      "The URL's hash sets the view: #t=3.5&eye=x,y,z&target=x,y,z&hide=forces,map&play=1.\n"
      "three.js comes from Debian's libjs-three (or $WOS_THREE_DIR). docs/viewer.md has more.\n\n"
      "Examples:\n"
      "  wos walk rod -o run && wos view run -o run/replay.html\n"
      "  wos plan rod -o plan.json --tree\n"
      "  wos view plan.json --scenario rod --tree -o plan.html");
  app.add_option("input", o->input, "A run directory of `wos walk`, or a plan.json")->required();
  app.add_option("-o,--output", o->output, "Replay page to write (default: RUN_DIR/replay.html)");
  app.add_option("--scenario", o->scenario,
                 "The plan's scenario (file or bundled name; for a plan.json only)");
  app.add_flag("--tree", o->tree, "Draw the planner's tree (a plan.json written with --tree)");
  return [o]() {
    std::error_code ec;
    const bool runDirectory = fs::is_directory(o->input, ec);
    if (!runDirectory && !fs::is_regular_file(o->input, ec))
      throw InputError(o->input, "input", "no such run directory or plan file");
    std::string output = o->output;
    if (output.empty()) {
      if (!runDirectory) throw InputError("command line", "-o", "required for a plan.json");
      output = (fs::path(o->input) / "replay.html").string();
    }
    // The inputs the page is made of, which the output may not replace.
    std::vector<std::string> inputs;
    std::string scenario;
    if (runDirectory) {
      if (!o->scenario.empty())
        throw InputError("command line", "--scenario",
                         "only for a plan.json (a run names its own)");
      for (const char* f : {"summary.json", "log.csv", "trajectory.csv", "footsteps.json",
                            "plan.json", "replans.json", "map.json"})
        inputs.push_back((fs::path(o->input) / f).string());
    } else {
      if (o->scenario.empty())
        throw InputError("command line", "--scenario", "required with a plan.json");
      scenario = planning::resolveScenario(o->scenario);
      inputs = {o->input, scenario};
    }
    OutputFile out(output, "-o", inputs);
    const nlohmann::json data = runDirectory
                                    ? pipeline::runReplayData(o->input)
                                    : pipeline::planReplayData(o->input, scenario, o->tree);
    out.stream() << pipeline::replayHtml(data);
    out.commit();
    const std::uintmax_t bytes = fs::file_size(output, ec);  // none for /dev/null
    spdlog::info("wrote {} ({}{} frames)", output,
                 ec ? std::string() : fmt::format("{:.1f} MB; ", static_cast<double>(bytes) / 1e6),
                 data["frames"]["count"].get<std::size_t>());
    return static_cast<int>(kOk);
  };
}

const Register reg{
    {"view", "Write an interactive 3D replay (HTML) of a walk or a plan", setupView, 55}};

}  // namespace
}  // namespace wos::cli
