// `wos show`: draws a scenario's map from above (heights or clearance), the start and the goal.
#include <spdlog/spdlog.h>

#include <string>

#include "command.hpp"
#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"
#include "wos/planning/planner_factory.hpp"
#include "wos/terrain/map_io.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos/viz/map_painter.hpp"

namespace wos::cli {
namespace {

/// Options of `wos show`.
struct ShowOptions {
  std::string scenario;              ///< scenario file
  std::string output;                ///< picture file (.png or .svg)
  bool clearance = false;            ///< draw the clearance layer
  double clearanceThreshold = 0.16;  ///< [m]
  double pixelsPerMetre = 0.0;       ///< 0: automatic
  double time = 0.0;                 ///< the world as it is at this time [s]
  std::string mapOutput;             ///< also write the map drawn as a map file (NAME.json)
};

std::function<int()> setupShow(CLI::App& app) {
  auto opt = std::make_shared<ShowOptions>();
  app.footer(
      "\nThe picture shows the elevation map on a viridis colour scale (colour bar in metres; "
      "walls\n"
      "and crates, i.e. patches higher than one 0.16 m step above the walkable levels, in brick\n"
      "red), holes (no ground) in black, unknown cells hatched grey, height discontinuities "
      "shaded\n"
      "(light from the north-west), the start stance (left foot blue, right foot orange, a tick\n"
      "towards the toe), the goal disc in magenta, a metric scale bar and the title. With\n"
      "--clearance it shows the clearance map instead (distance [m] to the nearest cell whose\n"
      "height differs by more than the threshold; paper Sec. 3.2.2). x points right, y up.\n\n"
      "Examples:\n"
      "  wos show data/scenarios/rod.yaml -o rod.png\n"
      "  wos show data/scenarios/corridor.yaml -o corridor.svg --clearance\n"
      "  wos show data/scenarios/maze.yaml -o maze.png --ppm 200\n"
      "  wos show data/scenarios/maze_dynamic.yaml -o maze-45s.png --time 45\n"
      "  wos show data/scenarios/rod.yaml -o rod.png --map-out maps/rod.json");
  app.add_option("scenario", opt->scenario, "Scenario file (YAML, see docs/scenario-format.md)")
      ->required();
  app.add_option("-o,--output", opt->output,
                 "Picture to write: FILE.png (raster) or FILE.svg (vector)")
      ->required();
  app.add_flag("--clearance", opt->clearance, "Draw the clearance layer instead of the heights");
  app.add_option("--clearance-threshold", opt->clearanceThreshold,
                 "Height difference that bounds the clearance, max(dz-, dz+) [m]")
      ->check(finite())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--ppm", opt->pixelsPerMetre,
                 "Scale in pixels per metre (default: the map's longer side is ~900 px)")
      ->check(finite())
      ->check(CLI::Range(1.0, 2000.0));
  app.add_option("--time", opt->time,
                 "Draw the world as it is at this time [s]: the moving obstacles present then, "
                 "where they are then (default 0)")
      ->check(finite())
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  app.add_option("--map-out", opt->mapOutput,
                 "Also write the elevation map drawn as a map file NAME.json (+ NAME.elevation.npy "
                 "beside it, docs/terrain.md), e.g. for a scenario's terrain.map");
  return [opt]() {
    const std::string path = planning::resolveScenario(opt->scenario);
    viz::pictureFormatOf(opt->output);
    if (!opt->mapOutput.empty() && !opt->mapOutput.ends_with(".json"))
      throw InputError("command line", "--map-out", "must end in .json",
                       "'" + opt->mapOutput + "'");
    checkOutputPaths({{"-o", opt->output}, {"--map-out", opt->mapOutput}}, {path});
    const Scenario s = loadScenario(path);
    if (s.terrain && !opt->mapOutput.empty())
      checkOutputPaths({{"--map-out", opt->mapOutput}}, {s.terrain->file});
    const ElevationMap map = buildElevationMap(s, opt->time);
    viz::ScenarioPictureOptions po;
    po.clearance = opt->clearance;
    po.clearanceThreshold = opt->clearanceThreshold;
    po.layout.pixelsPerMetre = opt->pixelsPerMetre;
    const viz::MapPainter painter = viz::paintScenario(s, map, po);
    painter.save(opt->output);
    if (!opt->mapOutput.empty()) {
      saveElevationMap(map, opt->mapOutput);
      spdlog::info("wrote {} ({} x {} cells)", opt->mapOutput, map.cellsX(), map.cellsY());
    }
    spdlog::info("wrote {} ({} x {} px, {:.0f} px/m)", opt->output, painter.width(),
                 painter.height(), painter.pixelsPerMetre());
    return static_cast<int>(kOk);
  };
}

const Register reg{
    {"show", "Draw a scenario's map (heights or clearance) to PNG or SVG", setupShow, 10}};

}  // namespace
}  // namespace wos::cli
