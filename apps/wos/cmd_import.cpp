// `wos import`: terrain from other tools into a wos elevation map (docs/terrain.md "Importing
// terrain"): height-map images, GeoTIFF DEMs, point clouds (fused with the on-line mapper) and
// triangle meshes (ray-cast from above). Writes the map files and a picture; prints a summary.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

#include "command.hpp"
#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"
#include "wos/import/geotiff.hpp"
#include "wos/import/heightmap.hpp"
#include "wos/import/mesh.hpp"
#include "wos/import/point_cloud.hpp"
#include "wos/terrain/map_io.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos/viz/map_painter.hpp"

namespace wos::cli {
namespace {

namespace fs = std::filesystem;

/// Options of `wos import`.
struct ImportOptions {
  std::string kind;              ///< heightmap, geotiff, cloud or mesh
  std::string input;             ///< the file to import
  std::string output;            ///< OUT.json
  std::string png;               ///< picture (default OUT.elevation.png)
  double resolution = 0.0;       ///< 0: the input's own (rasters) or 0.02 m
  std::vector<double> bounds;    ///< XMIN YMIN XMAX YMAX [m]
  double sigma = 0.01;           ///< cloud: per-point height sigma [m]
  bool snap = false;             ///< cloud: snap onto levels
  double snapTolerance = 0.015;  ///< cloud: half-width of a level [m]
  int snapMinCells = 50;         ///< cloud: fewest cells of a level
  int samples = 1;               ///< mesh: rays per cell along each axis
  std::string miss = "unknown";  ///< mesh: cells no ray hits
  std::string up = "z";          ///< mesh: up axis
  double scale = 1.0;            ///< mesh: metres per unit
  std::string scenarioOut;       ///< S.yaml: a scenario on the map (terrain.map), or ""
  std::vector<double> start;     ///< LX LY LYAW RX RY RYAW [m, rad] of --scenario-out
  std::string swing = "R";       ///< the first swing foot of --scenario-out
  std::vector<double> goal;      ///< X Y [RADIUS] [m] of --scenario-out
};

// The sidecar YAML of a height map given as the image or as the YAML itself.
std::string heightmapSpec(const std::string& input) {
  const fs::path p(input);
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".yaml" || ext == ".yml") return input;
  fs::path yaml = p;
  yaml.replace_extension(".yaml");
  std::error_code ec;
  if (!fs::exists(yaml, ec))
    throw InputError(input, "sidecar", "a height-map image needs its YAML beside it",
                     yaml.string());
  return yaml.string();
}

nlohmann::ordered_json summarise(const ElevationMap& map) {
  std::size_t known = 0, holes = 0, unknown = 0;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  const Eigen::MatrixXf& z = map.elevationLayer();
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (ElevationMap::isGround(z(i))) {
      ++known;
      lo = std::min(lo, z(i));
      hi = std::max(hi, z(i));
    } else if (ElevationMap::isHole(z(i))) {
      ++holes;
    } else {
      ++unknown;
    }
  }
  const double total = static_cast<double>(z.size());
  nlohmann::ordered_json j;
  j["resolution"] = map.resolution();
  j["origin"] = {map.origin().x(), map.origin().y()};
  j["cells"] = {map.cellsX(), map.cellsY()};
  j["known_fraction"] = total > 0 ? static_cast<double>(known) / total : 0.0;
  j["ground_cells"] = known;
  j["hole_cells"] = holes;
  j["unknown_cells"] = unknown;
  if (known > 0)
    j["height_range"] = {lo, hi};
  else
    j["height_range"] = nullptr;
  return j;
}

int run(const ImportOptions& o) {
  std::string ext = fs::path(o.output).extension().string();
  if (ext != ".json") throw InputError(o.output, "-o", "the map header must end in .json", ext);
  const std::string png =
      o.png.empty() ? fs::path(o.output).replace_extension(".elevation.png").string() : o.png;
  viz::pictureFormatOf(png);
  const std::string elevationNpy =
      (fs::path(o.output).parent_path() / (fs::path(o.output).stem().string() + ".elevation.npy"))
          .string();
  const std::string varianceNpy =
      (fs::path(o.output).parent_path() / (fs::path(o.output).stem().string() + ".variance.npy"))
          .string();
  std::string sidecar = o.kind == "heightmap" ? heightmapSpec(o.input) : "";
  std::string image;
  if (!sidecar.empty()) image = importer::loadHeightmapSpec(sidecar).image;
  if (!o.scenarioOut.empty() && (o.start.empty() || o.goal.empty()))
    throw InputError(o.scenarioOut, "--scenario-out", "needs --start and --goal", o.scenarioOut);
  if (o.scenarioOut.empty() && (!o.start.empty() || !o.goal.empty()))
    throw InputError("", o.start.empty() ? "--goal" : "--start", "needs --scenario-out", "");
  checkOutputPaths({{"-o", o.output},
                    {"--png", png},
                    {"-o", elevationNpy},
                    {"-o", varianceNpy},
                    {"--scenario-out", o.scenarioOut}},
                   {o.input, sidecar, image});

  importer::MapGeometry geometry;
  if (o.resolution > 0) geometry.resolution = o.resolution;
  if (!o.bounds.empty())
    geometry.bounds = Bounds{Vec2(o.bounds[0], o.bounds[1]), Vec2(o.bounds[2], o.bounds[3])};
  nlohmann::ordered_json extra;
  ElevationMap map;
  if (o.kind == "heightmap") {
    map = importer::importHeightmap(sidecar, geometry);
    extra["image"] = image;
  } else if (o.kind == "geotiff") {
    map = importer::importGeoTiff(o.input, geometry);
  } else if (o.kind == "cloud") {
    const importer::CloudPoints cloud = importer::readPointCloud(o.input);
    importer::CloudFusionOptions co;
    co.geometry = geometry;
    co.sigma = o.sigma;
    map = importer::fuseCloud(cloud.points, co, o.input);
    extra["points"] = cloud.points.size();
    extra["skipped_points"] = cloud.skipped;
    if (o.snap) {
      importer::LevelSnapOptions so;
      so.tolerance = o.snapTolerance;
      so.minCells = o.snapMinCells;
      const importer::LevelSnapResult r = importer::snapToLevels(map, so);
      extra["levels"] = r.levels;
      extra["snapped_cells"] = r.snapped;
      extra["unsnapped_cells"] = r.unsnapped;
    }
  } else {
    importer::MeshOptions mo;
    mo.geometry = geometry;
    mo.samples = o.samples;
    mo.missIsHole = o.miss == "hole";
    mo.up = o.up == "y" ? importer::UpAxis::Y : importer::UpAxis::Z;
    mo.scale = o.scale;
    const auto tris = importer::readMeshTriangles(o.input, mo);
    map = importer::rayCastFromAbove(tris, mo, o.input);
    extra["triangles"] = tris.size();
  }
  saveElevationMap(map, o.output);
  if (!o.scenarioOut.empty()) {
    // A scenario on the imported map: its ground is the map (terrain.map, an absolute path), the
    // start stance and the goal given; parsed back before it is written, so a start off the
    // map's known ground is refused here, naming the scenario file.
    Scenario sc;
    sc.name = fs::path(o.scenarioOut).stem().string();
    sc.description = fmt::format("imported by wos import {} from {}", o.kind, o.input);
    sc.terrain = TerrainMap{fs::absolute(o.output).lexically_normal().string(),
                            std::make_shared<const ElevationMap>(map)};
    sc.resolution = map.resolution();
    sc.bounds = map.bounds();
    sc.startLeft = {Vec2(o.start[0], o.start[1]), o.start[2]};
    sc.startRight = {Vec2(o.start[3], o.start[4]), o.start[5]};
    sc.startSwing = o.swing == "L" ? Foot::Left : Foot::Right;
    sc.goal.center = Vec2(o.goal[0], o.goal[1]);
    if (o.goal.size() == 3) sc.goal.radius = o.goal[2];
    const std::string text = toYaml(sc);
    parseScenario(text, o.scenarioOut);
    writeTextFile(o.scenarioOut, text, "--scenario-out", {o.input, sidecar, image});
  }

  viz::MapPainter painter(map.bounds());
  painter.drawElevation(map);
  painter.setTitle(fmt::format("imported {}: {}", o.kind, fs::path(o.input).filename().string()));
  const nlohmann::ordered_json s = summarise(map);
  painter.setSubtitle(fmt::format("{} x {} cells of {:g} m, {:.1f}% known", map.cellsX(),
                                  map.cellsY(), map.resolution(),
                                  100 * s["known_fraction"].get<double>()));
  painter.save(png);

  nlohmann::ordered_json j;
  j["kind"] = o.kind;
  j["input"] = o.input;
  j["map"] = o.output;
  j["picture"] = png;
  if (!o.scenarioOut.empty()) j["scenario"] = o.scenarioOut;
  for (const auto& [k, v] : s.items()) j[k] = v;
  for (const auto& [k, v] : extra.items()) j[k] = v;
  std::cout << j.dump(1) << "\n";
  return kOk;
}

std::function<int()> setupImport(CLI::App& app) {
  auto o = std::make_shared<ImportOptions>();
  app.description(
      "Import terrain into a wos elevation map (OUT.json + OUT.elevation.npy, docs/terrain.md)\n"
      "and draw it (OUT.elevation.png). Prints a JSON summary (cells, known fraction, height "
      "range).\n"
      "Unknown cells stay unknown (NaN): the planners treat them as infeasible.");
  app.footer(
      "\nKinds:\n"
      "  heightmap  an 8- or 16-bit grey PNG with a sidecar YAML (resolution [m/px], origin [m] "
      "of\n"
      "             its lower-left corner, height_scale [m per grey level], height_offset,\n"
      "             nodata, hole); INPUT is the YAML or the PNG with the YAML beside it.\n"
      "             Image row 0 is the maximum y (north up).\n"
      "  geotiff    band 1 of a north-up GeoTIFF in a metric CRS (GDAL); nodata -> unknown,\n"
      "             the band's scale and offset applied; x, y are the raster's coordinates.\n"
      "  cloud      a PLY (ascii or binary) or PCD (ascii or binary) point cloud, fused with the\n"
      "             on-line elevation mapper (per-point height sigma --sigma). The fused heights\n"
      "             are noisy: --snap-levels groups them into horizontal levels so that the\n"
      "             off-line planner (\"same height\" within 0.1 mm) can plan on it.\n"
      "  mesh       an STL (ascii or binary) or OBJ mesh, ray-cast from above: each cell the\n"
      "             highest surface over its centre (or the max of --samples N x N rays).\n"
      "Cells take the maximum of the pixels they overlap when --resolution differs from the\n"
      "input's pixel size (thin walls are kept).\n\n"
      "Examples:\n"
      "  wos import heightmap stairs.yaml -o stairs.json --resolution 0.02\n"
      "  wos import geotiff dem.tif -o dem.json --bounds 500000 4600000 500010 4600008\n"
      "  wos import cloud scan.ply -o scan.json --snap-levels\n"
      "  wos import mesh spacious.stl -o spacious.json\n"
      "  wos plan SCENARIO --map stairs.json --start 0.5 1.6 0 0.5 1.4 0 -o plan.json\n"
      "  wos import mesh spacious.stl -o spacious.json --scenario-out spacious-mesh.yaml \\\n"
      "      --start 0 7.4 -1.5708 -0.2 7.4 -1.5708 --goal -0.4 0.9 && wos walk "
      "spacious-mesh.yaml");
  app.add_option("kind", o->kind, "What INPUT is: heightmap, geotiff, cloud or mesh")
      ->required()
      ->check(CLI::IsMember({"heightmap", "geotiff", "cloud", "mesh"}));
  app.add_option("input", o->input, "The file to import")->required()->check(CLI::ExistingFile);
  app.add_option("-o,--output", o->output, "The map to write: OUT.json (layers beside it)")
      ->required();
  app.add_option("--png", o->png, "The picture of the map (PNG or SVG; default OUT.elevation.png)");
  app.add_option("--resolution", o->resolution,
                 "Cell side [m] (default: the pixel size of rasters, 0.02 m otherwise)")
      ->check(CLI::Range(0.005, 0.2));
  app.add_option("--bounds", o->bounds,
                 "Map extent XMIN YMIN XMAX YMAX [m] (default: the input's); cells beyond the "
                 "input stay unknown")
      ->expected(4);
  app.add_option("--sigma", o->sigma, "cloud: standard deviation of each point's height [m]")
      ->check(CLI::Range(1e-4, 0.1))
      ->capture_default_str();
  app.add_flag("--snap-levels", o->snap,
               "cloud: snap the fused heights onto horizontal levels (docs/terrain.md)");
  app.add_option("--snap-tolerance", o->snapTolerance,
                 "cloud: a level holds the heights within this of its centre [m]")
      ->check(CLI::Range(1e-4, 0.1))
      ->capture_default_str();
  app.add_option("--snap-min-cells", o->snapMinCells, "cloud: fewest cells of a level")
      ->check(CLI::Range(1, 1 << 30))
      ->capture_default_str();
  app.add_option("--samples", o->samples, "mesh: rays per cell along each axis (1: the centre)")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  app.add_option("--miss", o->miss, "mesh: cells no ray hits are unknown or holes")
      ->check(CLI::IsMember({"unknown", "hole"}))
      ->capture_default_str();
  app.add_option("--up", o->up, "mesh: the mesh's up axis (y: mesh (x, y, z) -> (x, -z, y))")
      ->check(CLI::IsMember({"z", "y"}))
      ->capture_default_str();
  app.add_option("--scale", o->scale, "mesh: metres per mesh unit (0.001 for millimetres)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--scenario-out", o->scenarioOut,
                 "Also write a scenario on the map (terrain: {map: OUT.json}) for wos plan / "
                 "wos walk; needs --start and --goal");
  app.add_option("--start", o->start,
                 "--scenario-out's start stance: LX LY LYAW RX RY RYAW [m, rad] (on known "
                 "ground of the map)")
      ->expected(6)
      ->check(finite());
  app.add_option("--swing", o->swing, "--scenario-out's first swing foot")
      ->check(CLI::IsMember({"L", "R"}))
      ->capture_default_str();
  app.add_option("--goal", o->goal, "--scenario-out's goal region: X Y [RADIUS] [m] (0.5 m)")
      ->expected(2, 3)
      ->check(finite());
  return [o]() { return run(*o); };
}

const Register reg{
    {"import", "Import terrain (height-map PNG, GeoTIFF, PLY/PCD cloud, STL/OBJ mesh) as a map",
     setupImport, 25}};

}  // namespace
}  // namespace wos::cli
