#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "wos/core/error.hpp"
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
