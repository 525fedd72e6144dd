#include "wos/terrain/scenario.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <system_error>

#include "wos/core/yaml_reader.hpp"
#include "wos/terrain/map_io.hpp"

namespace wos {
namespace {

std::string fmtNum(double v) {
  return fmt::format("{:g}", v);
}

std::string fmtPose(const FootPose& p) {
  return fmt::format("[{:g}, {:g}, {:g}]", p.xy.x(), p.xy.y(), p.yaw);
}

// Separating-axis test for two oriented rectangles (positive-area overlap).
bool rectsOverlap(const OrientedRect& a, const OrientedRect& b) {
  const auto ca = a.corners(), cb = b.corners();
  for (const OrientedRect* r : {&a, &b}) {
    for (double ang : {r->yaw, r->yaw + 0.5 * 3.14159265358979323846}) {
      const Vec2 axis(std::cos(ang), std::sin(ang));
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& p : ca)
        amin = std::min(amin, p.dot(axis)), amax = std::max(amax, p.dot(axis));
      for (const auto& p : cb)
        bmin = std::min(bmin, p.dot(axis)), bmax = std::max(bmax, p.dot(axis));
      if (amax <= bmin + 1e-9 || bmax <= amin + 1e-9) return false;
    }
  }
  return true;
}

// Limits of meaning (docs/scenario-format.md): a world within 10 km of its origin, heights
// within 100 m, at most 100,000 patches that together cover at most 1e9 map cells.
constexpr double kMaxCoordinate = 1.0e4;  // [m]
constexpr double kMaxHeight = 100.0;      // [m]
constexpr std::size_t kMaxPatches = 100000;
constexpr double kMaxPatchCells = 1.0e9;

Vec2 checkedPoint(YamlMap& m, const std::string& key) {
  const Vec2 v = m.vec2(key);
  if (v.cwiseAbs().maxCoeff() > kMaxCoordinate)
    m.fail(key, "must lie within 10 km (1e4 m) of the origin",
           fmt::format("[{:g}, {:g}]", v.x(), v.y()));
  return v;
}

double checkedHeight(YamlMap& m, const std::string& key) {
  const double h = m.number(key);
  if (std::abs(h) > kMaxHeight) m.fail(key, "must lie in [-100, 100] m", fmtNum(h));
  return h;
}

Patch readPatch(YamlMap& p) {
  Patch patch;
  patch.center = checkedPoint(p, "center");
  patch.size = p.vec2("size");
  if (!(patch.size.x() > 0) || !(patch.size.y() > 0))
    p.fail("size", "both sides must be positive",
           fmt::format("[{:g}, {:g}]", patch.size.x(), patch.size.y()));
  if (patch.size.maxCoeff() > 2.0 * kMaxCoordinate)
    p.fail("size", "a side longer than 20 km",
           fmt::format("[{:g}, {:g}]", patch.size.x(), patch.size.y()));
  patch.yaw = p.number("yaw", 0.0);
  if (std::abs(patch.yaw) > 100.0) p.fail("yaw", "must lie in [-100, 100] rad", fmtNum(patch.yaw));
  patch.height = checkedHeight(p, "height");
  patch.name = p.string("name", "");
  p.finish();
  return patch;
}

FootPose readFootPose(YamlMap& m, const std::string& key) {
  const auto v = m.numbers(key, 3);
  if (std::abs(v[0]) > kMaxCoordinate || std::abs(v[1]) > kMaxCoordinate || std::abs(v[2]) > 100.0)
    m.fail(key, "x, y must lie within 1e4 m and the yaw within 100 rad",
           fmt::format("[{:g}, {:g}, {:g}]", v[0], v[1], v[2]));
  return {Vec2(v[0], v[1]), v[2]};
}

// Describes why a footprint is not on one patch, for error messages.
std::string footprintProblem(const ElevationMap& map, const OrientedRect& fp) {
  bool hole = false, unknown = false, outside = false;
  std::set<float> heights;
  map.forEachCellIn(fp, [&](const CellIndex& c) {
    const float z = map.at(c);
    if (!map.contains(c))
      outside = true;
    else if (ElevationMap::isHole(z))
      hole = true;
    else if (ElevationMap::isUnknown(z))
      unknown = true;
    else
      heights.insert(z);
    return true;
  });
  if (outside) return "the foot's footprint leaves the map";
  if (unknown) return "the foot's footprint covers unknown cells of the terrain map";
  if (hole) return "the foot's footprint covers a hole (no ground)";
  if (heights.size() > 6)  // a noisy map: the range, not every value
    return "the foot is not fully on one patch: its footprint covers " +
           std::to_string(heights.size()) + " heights from " + fmtNum(*heights.begin()) + " to " +
           fmtNum(*heights.rbegin()) +
           " m (a fused, noisy map: snap it to levels, e.g. `wos import cloud --snap-levels`)";
  std::string hs;
  for (float z : heights) hs += (hs.empty() ? "" : ", ") + fmtNum(z);
  return "the foot is not fully on one patch: its footprint covers heights " + hs + " m";
}

}  // namespace

std::optional<double> footprintHeight(const ElevationMap& map, const OrientedRect& fp,
                                      double tolerance) {
  float first = ElevationMap::kUnknown;
  bool ok = true;
  map.forEachCellIn(fp, [&](const CellIndex& c) {
    const float z = map.at(c);
    if (!ElevationMap::isGround(z)) return ok = false;
    if (std::isnan(first))
      first = z;
    else if (std::abs(z - first) > tolerance)
      return ok = false;
    return true;
  });
  if (!ok || std::isnan(first)) return std::nullopt;
  return static_cast<double>(first);
}

Patch MovingObstacle::at(double t) const {
  Patch p = patch;
  if (path.empty()) return p;
  if (t <= path.front().t) {
    p.center = path.front().center;
  } else if (t >= path.back().t) {
    p.center = path.back().center;
  } else {
    for (std::size_t i = 1; i < path.size(); ++i)
      if (t < path[i].t) {
        const double a = (t - path[i - 1].t) / (path[i].t - path[i - 1].t);
        p.center = (1.0 - a) * path[i - 1].center + a * path[i].center;
        break;
      }
  }
  return p;
}

std::vector<Patch> Scenario::patchesAt(double t) const {
  std::vector<Patch> all = patches;
  for (const MovingObstacle& m : movingObstacles)
    if (m.activeAt(t)) all.push_back(m.at(t));
  return all;
}

namespace {
ElevationMap rasterize(const Scenario& s, const std::vector<Patch>& patches) {
  ElevationMap map(s.bounds, s.resolution,
                   s.ground ? static_cast<float>(*s.ground) : ElevationMap::kHole);
  if (s.terrain) map.elevationLayer() = s.terrain->map->elevationLayer();
  for (const Patch& p : patches) {
    const float top = static_cast<float>(p.height);
    map.forEachMapCellIn(p.section(), [&](const CellIndex& c) {
      const float z = map.at(c);
      if (!ElevationMap::isGround(z) || z < top) map.set(c, top);
      return true;
    });
  }
  return map;
}
}  // namespace

ElevationMap buildElevationMap(const Scenario& s) {
  return rasterize(s, s.patches);
}

ElevationMap buildElevationMap(const Scenario& s, double t) {
  return rasterize(s, s.patchesAt(t));
}

Stance initialStance(const Scenario& s, const ElevationMap& map) {
  const auto make = [&](Foot foot, const FootPose& p) {
    const auto z = footprintHeight(map, footprintOf(p.xy, p.yaw, s.foot));
    return Footstep{foot, Vec3(p.xy.x(), p.xy.y(), z.value_or(std::nan(""))), p.yaw};
  };
  const Footstep left = make(Foot::Left, s.startLeft), right = make(Foot::Right, s.startRight);
  return s.startSwing == Foot::Left ? Stance{left, right} : Stance{right, left};
}

namespace {

// The largest map header read for terrain.map [bytes]: a real one is a few hundred bytes.
constexpr std::uintmax_t kMaxMapHeaderBytes = 1 << 20;

// The scenario's `terrain` field: {map: PATH}, PATH relative to the scenario file's folder or
// absolute. Only a regular file named *.json of at most 1 MiB is opened (never a device, a fifo or
// a folder: a fuzzed path cannot hang the reader); map_io checks the rest.
TerrainMap readTerrain(YamlMap& t, const std::string& source) {
  namespace fs = std::filesystem;
  const std::string given = t.string("map");
  t.finish();
  if (given.empty()) t.fail("map", "must name a wos-elevation-map .json file", "\"\"");
  fs::path file(given);
  std::error_code ec;
  if (file.is_relative()) file = fs::absolute(fs::path(source), ec).parent_path() / file;
  file = file.lexically_normal();
  const std::string shown = "'" + given + "'";
  if (file.extension() != ".json") t.fail("map", "must name a wos-elevation-map .json file", shown);
  if (!fs::is_regular_file(file, ec))
    t.fail("map", "no such map file (" + file.string() + ")", shown);
  const auto size = fs::file_size(file, ec);
  if (ec || size > kMaxMapHeaderBytes)
    t.fail("map", "not a map header (larger than 1 MiB): " + file.string(), shown);
  const ElevationMap loaded = loadElevationMap(file.string());
  if (!(loaded.resolution() >= kMinResolution && loaded.resolution() <= kMaxResolution))
    t.fail("map",
           fmt::format("the map's resolution must lie in [{:g}, {:g}] m", kMinResolution,
                       kMaxResolution),
           fmtNum(loaded.resolution()));
  const Vec2 far = loaded.bounds().min.cwiseAbs().cwiseMax(loaded.bounds().max.cwiseAbs());
  if (far.maxCoeff() > kMaxCoordinate)
    t.fail("map", "the map must lie within 10 km (1e4 m) of the origin", file.string());
  for (Eigen::Index i = 0; i < loaded.elevationLayer().size(); ++i) {
    const float z = loaded.elevationLayer().data()[i];
    if (ElevationMap::isGround(z) && std::abs(z) > kMaxHeight)
      t.fail("map", "a height outside [-100, 100] m in " + file.string(), fmtNum(z));
  }
  // Only the elevation layer: a saved on-line map's variance or clearance means nothing here.
  auto map = std::make_shared<ElevationMap>(loaded.bounds(), loaded.resolution());
  if (map->cellsX() != loaded.cellsX() || map->cellsY() != loaded.cellsY())
    t.fail("map", "the map's grid cannot be rebuilt from its bounds", file.string());
  map->elevationLayer() = loaded.elevationLayer();
  return {file.string(), std::move(map)};
}

std::string fmtBounds(const Bounds& b) {
  return fmt::format("{{x: [{:g}, {:g}], y: [{:g}, {:g}]}}", b.min.x(), b.max.x(), b.min.y(),
                     b.max.y());
}

}  // namespace

Scenario parseScenario(const std::string& text, const std::string& source) {
  const YAML::Node root = parseYaml(text, source);
  if (!root || root.IsNull()) throw InputError(source, "", "the scenario file is empty");
  YamlMap m(root, source, "");
  Scenario s;
  s.source = source;
  s.name = m.string("name");
  if (s.name.empty()) m.fail("name", "must not be empty");
  s.description = m.string("description", "");
  if (m.has("terrain")) {
    YamlMap t = m.map("terrain");
    s.terrain = readTerrain(t, source);
  }
  if (s.terrain) {
    // The map's grid is the scenario's; resolution and bounds, if given, must agree with it.
    s.resolution = s.terrain->map->resolution();
    s.bounds = s.terrain->map->bounds();
    if (const auto r = m.optionalNumber("resolution"); r && std::abs(*r - s.resolution) > 1e-9)
      m.fail("resolution",
             fmt::format("disagrees with terrain.map's resolution ({:g} m)", s.resolution),
             fmtNum(*r));
    if (m.has("bounds")) {
      YamlMap b = m.map("bounds");
      const auto x = b.numbers("x", 2), y = b.numbers("y", 2);
      b.finish();
      const Bounds given{Vec2(x[0], y[0]), Vec2(x[1], y[1])};
      if ((given.min - s.bounds.min).cwiseAbs().maxCoeff() > 1e-6 ||
          (given.max - s.bounds.max).cwiseAbs().maxCoeff() > 1e-6)
        m.fail("bounds",
               "disagrees with terrain.map's bounds " + fmtBounds(s.bounds) +
                   " (leave it out: the map gives it)",
               fmtBounds(given));
    }
    if (m.has("ground"))
      m.fail("ground",
             "meaningless with terrain.map: the map gives the ground of every cell (leave it out)",
             fmtNum(m.number("ground")));
  } else {
    s.resolution = m.number("resolution", 0.02);
    if (s.resolution < kMinResolution || s.resolution > kMaxResolution)
      m.fail("resolution",
             fmt::format("must lie in [{:g}, {:g}] m", kMinResolution, kMaxResolution),
             fmtNum(s.resolution));
    {
      YamlMap b = m.map("bounds");
      const auto x = b.numbers("x", 2), y = b.numbers("y", 2);
      if (!(x[0] < x[1]))
        b.fail("x", "expected [min, max] with min < max", fmt::format("[{:g}, {:g}]", x[0], x[1]));
      if (!(y[0] < y[1]))
        b.fail("y", "expected [min, max] with min < max", fmt::format("[{:g}, {:g}]", y[0], y[1]));
      for (const auto& [k, v] : {std::pair{"x", x}, std::pair{"y", y}})
        if (std::abs(v[0]) > kMaxCoordinate || std::abs(v[1]) > kMaxCoordinate)
          b.fail(k, "must lie within 10 km (1e4 m) of the origin",
                 fmt::format("[{:g}, {:g}]", v[0], v[1]));
      b.finish();
      s.bounds = {Vec2(x[0], y[0]), Vec2(x[1], y[1])};
      const Vec2 n = ElevationMap::cellCounts(s.bounds, s.resolution);
      const double cells = n.x() * n.y();
      if (!(cells <= ElevationMap::kMaxCells))
        m.fail("bounds", "the map would have more than 40 million cells at this resolution",
               fmtNum(cells));
    }
    s.ground = m.optionalNumber("ground");
    if (s.ground && std::abs(*s.ground) > kMaxHeight)
      m.fail("ground", "must lie in [-100, 100] m", fmtNum(*s.ground));
  }
  s.friction = m.optionalNumber("friction");
  if (s.friction && !(*s.friction > 0.0 && *s.friction <= 5.0))
    m.fail("friction", "must lie in (0, 5]", fmtNum(*s.friction));
  if (!s.terrain || m.has("patches"))
    m.sequence(
        "patches",
        [&](const YAML::Node& n, const std::string& path) {
          YamlMap p(n, source, path);
          s.patches.push_back(readPatch(p));
        },
        /*allowEmpty=*/s.ground.has_value() || s.terrain.has_value());
  if (s.patches.size() > kMaxPatches)
    m.fail("patches", "more than 100,000 patches", std::to_string(s.patches.size()));
  {
    // The work of drawing them into the map: each patch's bounding box within the map.
    double cells = 0.0;
    for (const Patch& p : s.patches) {
      const OrientedRect r = p.section();
      Vec2 lo = r.center, hi = r.center;
      for (const Vec2& c : r.corners()) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
      lo = lo.cwiseMax(s.bounds.min);
      hi = hi.cwiseMin(s.bounds.max);
      if ((hi - lo).minCoeff() > 0.0) cells += (hi - lo).prod() / (s.resolution * s.resolution);
    }
    if (cells > kMaxPatchCells)
      m.fail("patches",
             "together they cover more than 1e9 map cells (drawing them would take "
             "minutes); merge overlapping patches",
             fmtNum(cells));
  }
  if (m.has("moving_obstacles")) {
    m.sequence("moving_obstacles", [&](const YAML::Node& n, const std::string& path) {
      YamlMap o(n, source, path);
      MovingObstacle mo;
      YamlMap p = o.map("patch");
      mo.patch = readPatch(p);
      mo.appearAt = o.number("appear_at", 0.0);
      if (o.has("disappear_at")) {
        mo.disappearAt = o.number("disappear_at");
        if (!(mo.disappearAt > mo.appearAt))
          o.fail("disappear_at", "must be later than appear_at", fmtNum(mo.disappearAt));
      }
      if (std::abs(mo.appearAt) > 1e6) o.fail("appear_at", "must lie in [-1e6, 1e6] s");
      if (o.has("path")) {
        o.sequence("path", [&](const YAML::Node& wn, const std::string& wpath) {
          YamlMap w(wn, source, wpath);
          Waypoint wp{w.number("t"), checkedPoint(w, "center")};
          if (std::abs(wp.t) > 1e6) w.fail("t", "must lie in [-1e6, 1e6] s", fmtNum(wp.t));
          if (!mo.path.empty() && !(wp.t > mo.path.back().t))
            w.fail("t", "waypoint times must increase", fmtNum(wp.t));
          w.finish();
          mo.path.push_back(wp);
        });
      }
      o.finish();
      s.movingObstacles.push_back(mo);
    });
  }
  if (m.has("robot")) {
    YamlMap r = m.map("robot");
    s.foot.length = r.number("foot_length", s.foot.length);
    s.foot.width = r.number("foot_width", s.foot.width);
    if (!(s.foot.length > 0) || s.foot.length > 1.0)
      r.fail("foot_length", "must lie in (0, 1] m", fmtNum(s.foot.length));
    if (!(s.foot.width > 0) || s.foot.width > 1.0)
      r.fail("foot_width", "must lie in (0, 1] m", fmtNum(s.foot.width));
    r.finish();
  }
  {
    YamlMap g = m.map("goal");
    s.goal.center = g.vec2("center");
    s.goal.radius = g.number("radius", 0.5);
    if (!(s.goal.radius > 0)) g.fail("radius", "must be positive", fmtNum(s.goal.radius));
    const double diagonal = (s.bounds.max - s.bounds.min).norm();
    if (s.goal.radius > diagonal)
      g.fail("radius", fmt::format("larger than the map's diagonal ({:g} m)", diagonal),
             fmtNum(s.goal.radius));
    if (!s.bounds.contains(s.goal.center))
      g.fail("center", "the goal lies outside the map bounds",
             fmt::format("[{:g}, {:g}]", s.goal.center.x(), s.goal.center.y()));
    g.finish();
  }
  YamlMap st = m.map("start");
  s.startLeft = readFootPose(st, "left");
  s.startRight = readFootPose(st, "right");
  const std::string swing = st.string("swing", "right");
  if (swing == "left")
    s.startSwing = Foot::Left;
  else if (swing == "right")
    s.startSwing = Foot::Right;
  else
    st.fail("swing", "expected 'left' or 'right'", "'" + swing + "'");
  st.finish();
  m.finish();

  // Geometric validation of the start stance against the map (as it is at t = 0).
  const ElevationMap map = buildElevationMap(s, 0.0);
  for (const auto& [key, pose] :
       {std::pair{"left", s.startLeft}, std::pair{"right", s.startRight}}) {
    const OrientedRect fp = footprintOf(pose.xy, pose.yaw, s.foot);
    if (!footprintHeight(map, fp)) st.fail(key, footprintProblem(map, fp), fmtPose(pose));
  }
  if (rectsOverlap(footprintOf(s.startLeft.xy, s.startLeft.yaw, s.foot),
                   footprintOf(s.startRight.xy, s.startRight.yaw, s.foot)))
    st.fail("right", "the two start feet overlap", fmtPose(s.startRight));
  return s;
}

Scenario loadScenario(const std::string& path) {
  return parseScenario(readTextFile(path), path);
}

std::string toYaml(const Scenario& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  const auto seq = [&](std::initializer_list<double> v) {
    e << YAML::Flow << YAML::BeginSeq;
    for (double x : v) e << x;
    e << YAML::EndSeq;
  };
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << s.name;
  if (!s.description.empty()) e << YAML::Key << "description" << YAML::Value << s.description;
  e << YAML::Key << "resolution" << YAML::Value << s.resolution;
  e << YAML::Key << "bounds" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "x" << YAML::Value;
  seq({s.bounds.min.x(), s.bounds.max.x()});
  e << YAML::Key << "y" << YAML::Value;
  seq({s.bounds.min.y(), s.bounds.max.y()});
  e << YAML::EndMap;
  if (s.terrain)
    e << YAML::Key << "terrain" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "map"
      << YAML::Value << s.terrain->file << YAML::EndMap;
  if (s.ground) e << YAML::Key << "ground" << YAML::Value << *s.ground;
  if (s.friction) e << YAML::Key << "friction" << YAML::Value << *s.friction;
  e << YAML::Key << "robot" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
    << "foot_length" << YAML::Value << s.foot.length << YAML::Key << "foot_width" << YAML::Value
    << s.foot.width << YAML::EndMap;
  const auto emitPatch = [&](const Patch& p) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "center" << YAML::Value;
    seq({p.center.x(), p.center.y()});
    e << YAML::Key << "size" << YAML::Value;
    seq({p.size.x(), p.size.y()});
    e << YAML::Key << "yaw" << YAML::Value << p.yaw;
    e << YAML::Key << "height" << YAML::Value << p.height;
    if (!p.name.empty()) e << YAML::Key << "name" << YAML::Value << p.name;
    e << YAML::EndMap;
  };
  e << YAML::Key << "patches" << YAML::Value << YAML::BeginSeq;
  for (const Patch& p : s.patches) emitPatch(p);
  e << YAML::EndSeq;
  if (!s.movingObstacles.empty()) {
    e << YAML::Key << "moving_obstacles" << YAML::Value << YAML::BeginSeq;
    for (const MovingObstacle& mo : s.movingObstacles) {
      e << YAML::BeginMap << YAML::Key << "patch" << YAML::Value;
      emitPatch(mo.patch);
      e << YAML::Key << "appear_at" << YAML::Value << mo.appearAt;
      if (std::isfinite(mo.disappearAt))
        e << YAML::Key << "disappear_at" << YAML::Value << mo.disappearAt;
      if (!mo.path.empty()) {
        e << YAML::Key << "path" << YAML::Value << YAML::BeginSeq;
        for (const Waypoint& w : mo.path) {
          e << YAML::Flow << YAML::BeginMap << YAML::Key << "t" << YAML::Value << w.t;
          e << YAML::Key << "center" << YAML::Value;
          seq({w.center.x(), w.center.y()});
          e << YAML::EndMap;
        }
        e << YAML::EndSeq;
      }
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::Key << "start" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "left" << YAML::Value;
  seq({s.startLeft.xy.x(), s.startLeft.xy.y(), s.startLeft.yaw});
  e << YAML::Key << "right" << YAML::Value;
  seq({s.startRight.xy.x(), s.startRight.xy.y(), s.startRight.yaw});
  e << YAML::Key << "swing" << YAML::Value << (s.startSwing == Foot::Left ? "left" : "right");
  e << YAML::EndMap;
  e << YAML::Key << "goal" << YAML::Value << YAML::Flow << YAML::BeginMap;
  e << YAML::Key << "center" << YAML::Value;
  seq({s.goal.center.x(), s.goal.center.y()});
  e << YAML::Key << "radius" << YAML::Value << s.goal.radius << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace wos
