#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "wos/core/error.hpp"
#include "wos/terrain/map_io.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos_test_temp.hpp"

using namespace wos;

namespace {

const char* kBase = R"(name: test
description: a step and a wall
resolution: 0.02
bounds: {x: [-1, 3], y: [-1, 1]}
ground: 0.0
patches:
  - {center: [1.0, 0.0], size: [0.4, 2.0], yaw: 0.0, height: 0.08, name: step}
  - {center: [2.0, 0.5], size: [0.2, 0.2], height: 1.2}
start: {left: [0.0, 0.1, 0.0], right: [0.0, -0.1, 0.0], swing: right}
goal: {center: [2.5, 0.0], radius: 0.5}
)";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

std::string errorOf(const std::string& yaml) {
  try {
    parseScenario(yaml, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

}  // namespace

TEST(Scenario, ParsesAndBuildsTheMap) {
  const Scenario s = parseScenario(kBase, "s.yaml");
  EXPECT_EQ(s.name, "test");
  ASSERT_EQ(s.patches.size(), 2u);
  EXPECT_EQ(s.patches[0].name, "step");
  EXPECT_EQ(s.startSwing, Foot::Right);
  const ElevationMap m = buildElevationMap(s);
  EXPECT_EQ(m.cellsX(), 200);
  EXPECT_EQ(m.cellsY(), 100);
  EXPECT_FLOAT_EQ(m.elevation(Vec2(0.0, 0.0)), 0.0f);
  EXPECT_FLOAT_EQ(m.elevation(Vec2(1.0, 0.0)), 0.08f);
  EXPECT_FLOAT_EQ(m.elevation(Vec2(0.81, 0.0)), 0.08f);
  EXPECT_FLOAT_EQ(m.elevation(Vec2(0.79, 0.0)), 0.0f);
  EXPECT_FLOAT_EQ(m.elevation(Vec2(2.0, 0.5)), 1.2f);
  const Stance st = initialStance(s, m);
  EXPECT_EQ(st.swing.foot, Foot::Right);
  EXPECT_EQ(st.support.foot, Foot::Left);
  EXPECT_DOUBLE_EQ(st.support.position.y(), 0.1);
  EXPECT_DOUBLE_EQ(st.support.position.z(), 0.0);
}

TEST(Scenario, HighestPatchWinsAndNoGroundIsAHole) {
  std::string y = replace(kBase, "ground: 0.0\n", "");
  y = replace(y, "patches:\n",
              "patches:\n  - {center: [0, 0], size: [1.0, 1.0], height: 0.0}\n  - {center: [1.0, "
              "0.0], size: [0.2, 0.2], height: 0.02}\n");
  const Scenario s = parseScenario(y, "s.yaml");
  const ElevationMap m = buildElevationMap(s);
  EXPECT_TRUE(ElevationMap::isHole(m.elevation(Vec2(-0.8, 0.8))));
  EXPECT_FLOAT_EQ(m.elevation(Vec2(1.0, 0.0)), 0.08f);  // 0.08 step above the 0.02 patch
}

TEST(Scenario, RoundTripThroughYaml) {
  const Scenario a = parseScenario(kBase, "s.yaml");
  const std::string text = toYaml(a);
  const Scenario b = parseScenario(text, "roundtrip.yaml");
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.description, a.description);
  EXPECT_EQ(b.resolution, a.resolution);
  EXPECT_EQ(b.bounds.min, a.bounds.min);
  EXPECT_EQ(b.bounds.max, a.bounds.max);
  EXPECT_EQ(b.ground, a.ground);
  ASSERT_EQ(b.patches.size(), a.patches.size());
  for (std::size_t i = 0; i < a.patches.size(); ++i) {
    EXPECT_EQ(b.patches[i].center, a.patches[i].center);
    EXPECT_EQ(b.patches[i].size, a.patches[i].size);
    EXPECT_EQ(b.patches[i].yaw, a.patches[i].yaw);
    EXPECT_EQ(b.patches[i].height, a.patches[i].height);
    EXPECT_EQ(b.patches[i].name, a.patches[i].name);
  }
  EXPECT_EQ(b.startLeft.xy, a.startLeft.xy);
  EXPECT_EQ(b.startRight.yaw, a.startRight.yaw);
  EXPECT_EQ(b.startSwing, a.startSwing);
  EXPECT_EQ(b.goal.center, a.goal.center);
  EXPECT_EQ(b.goal.radius, a.goal.radius);
  EXPECT_EQ(b.foot.length, a.foot.length);
  EXPECT_EQ(toYaml(b), text);
  EXPECT_TRUE(buildElevationMap(b).elevationLayer() == buildElevationMap(a).elevationLayer());
}

TEST(Scenario, LoadsFromFileAndNamesMissingFile) {
  const auto path = test::tempFile("wos_test_scenario", "scenario.yaml");
  std::ofstream(path) << kBase;
  EXPECT_EQ(loadScenario(path.string()).source, path.string());
  EXPECT_THROW(loadScenario("/nonexistent/s.yaml"), InputError);
}

struct BadCase {
  std::string from, to, message;
};

class ScenarioErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioErrors, NameFileFieldAndValue) {
  const BadCase& c = GetParam();
  EXPECT_EQ(errorOf(replace(kBase, c.from, c.to)), c.message);
}

INSTANTIATE_TEST_SUITE_P(
    Parser, ScenarioErrors,
    ::testing::Values(
        BadCase{"name: test\n", "", "s.yaml: name: missing required field"},
        BadCase{"name: test\n", "name: test\ncolour: red\n", "s.yaml: colour: unknown field"},
        BadCase{"resolution: 0.02", "resolution: 0.5",
                "s.yaml: resolution: must lie in [0.005, 0.2] m (got 0.5)"},
        BadCase{"resolution: 0.02", "resolution: .nan",
                "s.yaml: resolution: NaN is not allowed (got '.nan')"},
        BadCase{"resolution: 0.02", "resolution: fine",
                "s.yaml: resolution: expected a number (got 'fine')"},
        BadCase{"x: [-1, 3]", "x: [3, -1]",
                "s.yaml: bounds.x: expected [min, max] with min < max (got [3, -1])"},
        BadCase{"y: [-1, 1]", "y: [-1]",
                "s.yaml: bounds.y: expected a list of 2 numbers (got <sequence of 1>)"},
        BadCase{"x: [-1, 3]", "x: [-1, 3], z: [0, 1]", "s.yaml: bounds.z: unknown field"},
        BadCase{"size: [0.4, 2.0]", "size: [0.4, 0]",
                "s.yaml: patches[0].size: both sides must be positive (got [0.4, 0])"},
        BadCase{"size: [0.2, 0.2]", "size: [-0.2, 0.2]",
                "s.yaml: patches[1].size: both sides must be positive (got [-0.2, 0.2])"},
        BadCase{"height: 1.2}", "height: .inf}",
                "s.yaml: patches[1].height: infinity is not allowed (got '.inf')"},
        BadCase{"height: 1.2}", "height: 1.2, colour: red}",
                "s.yaml: patches[1].colour: unknown field"},
        BadCase{", height: 1.2}", "}", "s.yaml: patches[1].height: missing required field"},
        BadCase{"yaw: 0.0, height: 0.08", "yaw: zero, height: 0.08",
                "s.yaml: patches[0].yaw: expected a number (got 'zero')"},
        BadCase{"ground: 0.0", "ground: [0]",
                "s.yaml: ground: expected a number (got <sequence of 1>)"},
        BadCase{"swing: right", "swing: both",
                "s.yaml: start.swing: expected 'left' or 'right' (got 'both')"},
        BadCase{"left: [0.0, 0.1, 0.0]", "left: [0.0, 0.1]",
                "s.yaml: start.left: expected a list of 3 numbers (got <sequence of 2>)"},
        BadCase{"left: [0.0, 0.1, 0.0]", "left: [0.8, 0.1, 0.0]",
                "s.yaml: start.left: the foot is not fully on one patch: its footprint covers "
                "heights 0, 0.08 m (got [0.8, 0.1, 0])"},
        BadCase{"left: [0.0, 0.1, 0.0]", "left: [-0.95, 0.1, 0.0]",
                "s.yaml: start.left: the foot's footprint leaves the map (got [-0.95, 0.1, 0])"},
        BadCase{"right: [0.0, -0.1, 0.0]", "right: [0.0, 0.05, 0.0]",
                "s.yaml: start.right: the two start feet overlap (got [0, 0.05, 0])"},
        BadCase{"center: [2.5, 0.0]", "center: [3.5, 0.0]",
                "s.yaml: goal.center: the goal lies outside the map bounds (got [3.5, 0])"},
        BadCase{"radius: 0.5", "radius: -1", "s.yaml: goal.radius: must be positive (got -1)"},
        BadCase{"goal: {center: [2.5, 0.0], radius: 0.5}\n", "",
                "s.yaml: goal: missing required field"},
        BadCase{"patches:\n", "patches: 3\nold:\n", "s.yaml: patches: expected a list (got '3')"},
        BadCase{"bounds: {x: [-1, 3], y: [-1, 1]}", "bounds: {x: [-1, 3000], y: [-1, 3000]}",
                "s.yaml: bounds: the map would have more than 40 million cells at this resolution "
                "(got 2.2515e+10)"},
        BadCase{"name: test\n", "name: [test\n",
                "s.yaml: YAML syntax error at line 2, column 12: end of sequence flow not found"}));

TEST(Scenario, StartOverAHoleIsRejected) {
  std::string y = replace(kBase, "ground: 0.0\n", "");
  y = replace(y, "patches:\n",
              "patches:\n  - {center: [0.0, 0.26], size: [1.0, 0.48], height: 0.0}\n");
  EXPECT_EQ(
      errorOf(y),
      "s.yaml: start.right: the foot's footprint covers a hole (no ground) (got [0, -0.1, 0])");
}

TEST(Scenario, EmptyFileIsRejected) {
  EXPECT_EQ(errorOf(""), "s.yaml: the scenario file is empty");
}

TEST(Scenario, MovingObstacles) {
  const std::string y = replace(kBase, "start:", R"(moving_obstacles:
  - patch: {center: [1.5, 0.5], size: [0.3, 0.3], height: 1.0, name: crate}
    appear_at: 2.0
    disappear_at: 30.0
    path:
      - {t: 4.0, center: [1.5, 0.5]}
      - {t: 8.0, center: [1.5, -0.5]}
start:)");
  const Scenario s = parseScenario(y, "s.yaml");
  ASSERT_EQ(s.movingObstacles.size(), 1u);
  EXPECT_TRUE(s.isDynamic());
  const MovingObstacle& m = s.movingObstacles[0];
  EXPECT_FALSE(m.activeAt(1.0));
  EXPECT_TRUE(m.activeAt(2.0));
  EXPECT_FALSE(m.activeAt(30.0));
  EXPECT_TRUE(m.at(6.0).center.isApprox(Vec2(1.5, 0.0)));
  EXPECT_TRUE(m.at(100.0).center.isApprox(Vec2(1.5, -0.5)));
  EXPECT_EQ(s.patchesAt(1.0).size(), 2u);
  EXPECT_EQ(s.patchesAt(3.0).size(), 3u);
  EXPECT_FLOAT_EQ(buildElevationMap(s, 1.0).elevation(Vec2(1.5, 0.5)), 0.0f);
  EXPECT_FLOAT_EQ(buildElevationMap(s, 3.0).elevation(Vec2(1.5, 0.5)), 1.0f);
  EXPECT_FLOAT_EQ(buildElevationMap(s, 8.0).elevation(Vec2(1.5, -0.5)), 1.0f);
  EXPECT_FLOAT_EQ(buildElevationMap(s, 8.0).elevation(Vec2(1.5, 0.5)), 0.0f);
  // Round trip keeps the script.
  const Scenario b = parseScenario(toYaml(s), "rt.yaml");
  ASSERT_EQ(b.movingObstacles.size(), 1u);
  EXPECT_EQ(b.movingObstacles[0].path.size(), 2u);
  EXPECT_EQ(b.movingObstacles[0].disappearAt, 30.0);
  EXPECT_EQ(b.movingObstacles[0].patch.name, "crate");
  EXPECT_EQ(toYaml(b), toYaml(s));

  EXPECT_EQ(errorOf(replace(y, "disappear_at: 30.0", "disappear_at: 1.0")),
            "s.yaml: moving_obstacles[0].disappear_at: must be later than appear_at (got 1)");
  EXPECT_EQ(errorOf(replace(y, "{t: 8.0,", "{t: 3.0,")),
            "s.yaml: moving_obstacles[0].path[1].t: waypoint times must increase (got 3)");
  EXPECT_EQ(errorOf(replace(y, "appear_at: 2.0", "appear_at: 2.0\n    speed: 1")),
            "s.yaml: moving_obstacles[0].speed: unknown field");
  EXPECT_EQ(errorOf(replace(y, "size: [0.3, 0.3]", "size: [0.3, .nan]")),
            "s.yaml: moving_obstacles[0].patch.size[1]: NaN is not allowed (got '.nan')");
}

namespace {

// A 2 m x 1 m map at 0.02 m: ground 0 on x < 1, a 0.1 m step beyond, a band of unknown cells
// (NaN) across y in 1.5 <= x < 1.6 and a hole (-inf) at 0.6 <= x < 0.7, y >= 0.3.
ElevationMap sampleMap() {
  ElevationMap m(Bounds{Vec2(-0.5, -0.5), Vec2(1.5, 0.5)}, 0.02, 0.0f);
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = 0; iy < m.cellsY(); ++iy) {
      const Vec2 c = m.center({ix, iy});
      if (c.x() >= 1.0) m.set({ix, iy}, 0.1f);
      if (c.x() >= 1.3 && c.x() < 1.4) m.set({ix, iy}, ElevationMap::kUnknown);
      if (c.x() >= 0.6 && c.x() < 0.7 && c.y() >= 0.3) m.set({ix, iy}, ElevationMap::kHole);
    }
  return m;
}

const char* kMapScenario = R"(name: mapped
terrain: {map: world/map.json}
start: {left: [0.0, 0.1, 0.0], right: [0.0, -0.1, 0.0]}
goal: {center: [1.2, 0.0], radius: 0.2}
)";

// The folder of a map scenario: SCENARIO_DIR/world/map.json (+ .npy) and the scenario's path.
std::filesystem::path mapScenarioDir() {
  const auto dir = test::tempDir("wos_test_scenario_map");
  std::filesystem::create_directories(dir / "world");
  saveElevationMap(sampleMap(), (dir / "world" / "map.json").string());
  return dir;
}

std::string mapErrorOf(const std::string& yaml) {
  try {
    parseScenario(yaml, (mapScenarioDir() / "s.yaml").string());
  } catch (const InputError& e) {
    std::string what = e.what();
    const std::string dir = mapScenarioDir().string() + "/";
    for (auto at = what.find(dir); at != std::string::npos; at = what.find(dir))
      what.replace(at, dir.size(), "DIR/");
    return what;
  }
  return "<no error>";
}

}  // namespace

TEST(ScenarioTerrainMap, TheMapIsTheWorldWithItsUnknownCellsAndHoles) {
  const auto dir = mapScenarioDir();
  const Scenario s = parseScenario(kMapScenario, (dir / "s.yaml").string());
  ASSERT_TRUE(s.terrain);
  EXPECT_EQ(s.terrain->file, (dir / "world" / "map.json").string());
  EXPECT_DOUBLE_EQ(s.resolution, 0.02);
  EXPECT_NEAR(s.bounds.min.x(), -0.5, 1e-12);
  EXPECT_NEAR(s.bounds.max.y(), 0.5, 1e-12);
  EXPECT_TRUE(s.patches.empty());
  EXPECT_FALSE(s.ground);
  const ElevationMap m = buildElevationMap(s);
  const ElevationMap truth = sampleMap();
  ASSERT_EQ(m.cellsX(), truth.cellsX());
  ASSERT_EQ(m.cellsY(), truth.cellsY());
  EXPECT_TRUE(m.origin().isApprox(truth.origin()));
  int unknown = 0, holes = 0;
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = 0; iy < m.cellsY(); ++iy) {
      const float a = m.at({ix, iy}), b = truth.at({ix, iy});
      if (ElevationMap::isUnknown(b)) {
        EXPECT_TRUE(ElevationMap::isUnknown(a));
        ++unknown;
      } else if (ElevationMap::isHole(b)) {
        EXPECT_TRUE(ElevationMap::isHole(a));
        ++holes;
      } else {
        EXPECT_EQ(a, b);
      }
    }
  EXPECT_EQ(unknown, 5 * 50);
  EXPECT_EQ(holes, 5 * 10);
  EXPECT_TRUE(m.layerNames().empty());
  EXPECT_DOUBLE_EQ(initialStance(s, m).support.position.z(), 0.0);
}

TEST(ScenarioTerrainMap, PatchesAreDrawnOnTopAndTheHighestWins) {
  const auto dir = mapScenarioDir();
  const std::string y = replace(kMapScenario, "start:", R"(patches:
  - {center: [0.5, 0.0], size: [0.2, 0.2], height: 0.3}
  - {center: [1.35, 0.0], size: [0.2, 0.2], height: 0.05}
  - {center: [1.2, -0.3], size: [0.2, 0.2], height: 0.05}
start:)");
  const Scenario s = parseScenario(y, (dir / "s.yaml").string());
  ASSERT_EQ(s.patches.size(), 3u);
  const ElevationMap m = buildElevationMap(s);
  EXPECT_FLOAT_EQ(m.elevation(Vec2(0.5, 0.0)), 0.3f);    // above the map's 0
  EXPECT_FLOAT_EQ(m.elevation(Vec2(1.35, 0.0)), 0.05f);  // over unknown cells: known now
  EXPECT_FLOAT_EQ(m.elevation(Vec2(1.2, -0.3)), 0.1f);   // below the map's 0.1 step: the map's
  EXPECT_TRUE(ElevationMap::isUnknown(m.elevation(Vec2(1.35, 0.3))));
}

TEST(ScenarioTerrainMap, RoundTripsThroughYamlFromAnywhere) {
  const auto dir = mapScenarioDir();
  const Scenario a = parseScenario(kMapScenario, (dir / "s.yaml").string());
  const std::string text = toYaml(a);
  EXPECT_NE(text.find("terrain: {map: " + a.terrain->file + "}"), std::string::npos) << text;
  // The written path is absolute: the YAML reads the same map wherever it is parsed.
  const Scenario b = test::fromAnotherDirectory([&] { return parseScenario(text, "rt.yaml"); });
  ASSERT_TRUE(b.terrain);
  EXPECT_EQ(b.terrain->file, a.terrain->file);
  EXPECT_EQ(b.resolution, a.resolution);
  EXPECT_EQ(b.bounds.min, a.bounds.min);
  EXPECT_EQ(b.bounds.max, a.bounds.max);
  EXPECT_EQ(toYaml(b), text);
  const ElevationMap ma = buildElevationMap(a), mb = buildElevationMap(b);
  // NaN != NaN: compare the bit patterns.
  ASSERT_EQ(ma.elevationLayer().size(), mb.elevationLayer().size());
  EXPECT_EQ(std::memcmp(ma.elevationLayer().data(), mb.elevationLayer().data(),
                        sizeof(float) * static_cast<std::size_t>(ma.elevationLayer().size())),
            0);
}

TEST(ScenarioTerrainMap, AgreeingResolutionAndBoundsAreAccepted) {
  const auto dir = mapScenarioDir();
  const std::string y = replace(
      kMapScenario, "start:", "resolution: 0.02\nbounds: {x: [-0.5, 1.5], y: [-0.5, 0.5]}\nstart:");
  EXPECT_NO_THROW(parseScenario(y, (dir / "s.yaml").string()));
}

TEST(ScenarioTerrainMap, ErrorsNameFileFieldAndValue) {
  const std::string base = kMapScenario;
  EXPECT_EQ(mapErrorOf(replace(base, "world/map.json", "world/none.json")),
            "DIR/s.yaml: terrain.map: no such map file (DIR/world/none.json) (got "
            "'world/none.json')");
  EXPECT_EQ(mapErrorOf(replace(base, "world/map.json", "world/map.elevation.npy")),
            "DIR/s.yaml: terrain.map: must name a wos-elevation-map .json file (got "
            "'world/map.elevation.npy')");
  EXPECT_EQ(mapErrorOf(replace(base, "world/map.json", "/dev/zero")),
            "DIR/s.yaml: terrain.map: must name a wos-elevation-map .json file (got '/dev/zero')");
  EXPECT_EQ(mapErrorOf(replace(base, "{map: world/map.json}", "{map: world/map.json, z: 1}")),
            "DIR/s.yaml: terrain.z: unknown field");
  EXPECT_EQ(mapErrorOf(replace(base, "start:", "resolution: 0.04\nstart:")),
            "DIR/s.yaml: resolution: disagrees with terrain.map's resolution (0.02 m) (got 0.04)");
  EXPECT_EQ(mapErrorOf(replace(base, "start:", "bounds: {x: [-1, 1.5], y: [-0.5, 0.5]}\nstart:")),
            "DIR/s.yaml: bounds: disagrees with terrain.map's bounds {x: [-0.5, 1.5], y: [-0.5, "
            "0.5]} (leave it out: the map gives it) (got {x: [-1, 1.5], y: [-0.5, 0.5]})");
  EXPECT_EQ(mapErrorOf(replace(base, "start:", "ground: 0\nstart:")),
            "DIR/s.yaml: ground: meaningless with terrain.map: the map gives the ground of every "
            "cell (leave it out) (got 0)");
  // The start stance must stand on known ground of one height.
  EXPECT_EQ(mapErrorOf(replace(base, "left: [0.0, 0.1, 0.0]", "left: [1.33, 0.1, 0.0]")),
            "DIR/s.yaml: start.left: the foot's footprint covers unknown cells of the terrain map "
            "(got [1.33, 0.1, 0])");
  EXPECT_EQ(mapErrorOf(replace(base, "left: [0.0, 0.1, 0.0]", "left: [0.65, 0.35, 0.0]")),
            "DIR/s.yaml: start.left: the foot's footprint covers a hole (no ground) (got [0.65, "
            "0.35, 0])");
  EXPECT_EQ(mapErrorOf(replace(base, "left: [0.0, 0.1, 0.0]", "left: [1.0, 0.1, 0.0]")),
            "DIR/s.yaml: start.left: the foot is not fully on one patch: its footprint covers "
            "heights 0, 0.1 m (got [1, 0.1, 0])");
  EXPECT_EQ(mapErrorOf(replace(base, "center: [1.2, 0.0]", "center: [2.2, 0.0]")),
            "DIR/s.yaml: goal.center: the goal lies outside the map bounds (got [2.2, 0])");
}

TEST(ScenarioTerrainMap, ANoisyMapsStartIsRefusedWithItsRangeNotEveryHeight) {
  // A fused, unsnapped map: every cell at its own height within +-2 mm. The error names the
  // range (not a hundred values) and the way out.
  const auto dir = mapScenarioDir();
  ElevationMap noisy(Bounds{Vec2(-0.5, -0.5), Vec2(1.5, 0.5)}, 0.02);
  for (int ix = 0; ix < noisy.cellsX(); ++ix)
    for (int iy = 0; iy < noisy.cellsY(); ++iy)
      noisy.set({ix, iy}, 0.002f * std::sin(0.7f * static_cast<float>(ix * noisy.cellsY() + iy)));
  saveElevationMap(noisy, (dir / "world" / "noisy.json").string());
  std::string yaml = kMapScenario;
  yaml.replace(yaml.find("world/map.json"), std::strlen("world/map.json"), "world/noisy.json");
  const std::string e = mapErrorOf(yaml);
  EXPECT_EQ(e.rfind("DIR/s.yaml: start.left: the foot is not fully on one patch: its footprint "
                    "covers ",
                    0),
            0u)
      << e;
  EXPECT_NE(e.find(" heights from -0.00"), std::string::npos) << e;
  EXPECT_NE(e.find("snap it to levels"), std::string::npos) << e;
  EXPECT_LT(e.size(), 300u) << e;
}

TEST(ScenarioTerrainMap, AMalformedMapIsAnInputErrorNamingTheMapFile) {
  const auto dir = mapScenarioDir();
  const auto bad = dir / "world" / "bad.json";
  std::ofstream(bad) << R"({"format": "wos-elevation-map", "version": 2})";
  EXPECT_EQ(mapErrorOf(replace(kMapScenario, "world/map.json", "world/bad.json")),
            "DIR/world/bad.json: version: unsupported version (got 2)");
  std::filesystem::create_directories(dir / "world" / "folder.json");
  EXPECT_EQ(mapErrorOf(replace(kMapScenario, "world/map.json", "world/folder.json")),
            "DIR/s.yaml: terrain.map: no such map file (DIR/world/folder.json) (got "
            "'world/folder.json')");
  // A map at a resolution the planner does not take.
  ElevationMap fine(Bounds{Vec2(-0.5, -0.5), Vec2(0.5, 0.5)}, 0.004, 0.0f);
  saveElevationMap(fine, (dir / "world" / "fine.json").string());
  EXPECT_EQ(mapErrorOf(replace(kMapScenario, "world/map.json", "world/fine.json")),
            "DIR/s.yaml: terrain.map: the map's resolution must lie in [0.005, 0.2] m (got 0.004)");
}
