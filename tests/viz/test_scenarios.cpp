// The scenario files of data/scenarios/: they load, their start and goal are sound, and they
// render.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "wos/terrain/scenario.hpp"
#include "wos/viz/map_painter.hpp"
#include "wos_test_temp.hpp"

namespace wos {
namespace {

namespace fs = std::filesystem;

fs::path dataDir() {
  if (const char* d = std::getenv("WOS_DATA_DIR")) return d;
  return fs::path(WOS_SOURCE_DIR) / "data";
}

std::vector<fs::path> scenarioFiles() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dataDir() / "scenarios"))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Scenarios, ThePapersFiveAndFig1ArePresent) {
  std::set<std::string> names;
  for (const auto& f : scenarioFiles()) names.insert(f.stem().string());
  for (const char* n : {"rod", "ditch", "corridor", "maze", "spacious", "fig1"})
    EXPECT_TRUE(names.count(n)) << n << ".yaml is missing";
}

class ScenarioFile : public ::testing::TestWithParam<fs::path> {};

TEST_P(ScenarioFile, LoadsWithSoundStartAndGoal) {
  const Scenario s = loadScenario(GetParam().string());
  EXPECT_EQ(s.name, GetParam().stem().string());
  EXPECT_DOUBLE_EQ(s.resolution, 0.02);
  EXPECT_DOUBLE_EQ(s.goal.radius, 0.5);
  const ElevationMap map = buildElevationMap(s);
  // Both start feet lie fully on one and the same patch height, about 0.2 m apart.
  const auto zl = footprintHeight(map, footprintOf(s.startLeft.xy, s.startLeft.yaw, s.foot));
  const auto zr = footprintHeight(map, footprintOf(s.startRight.xy, s.startRight.yaw, s.foot));
  ASSERT_TRUE(zl && zr);
  EXPECT_DOUBLE_EQ(*zl, *zr);
  EXPECT_NEAR((s.startLeft.xy - s.startRight.xy).norm(), 0.2, 0.05);
  // The left foot is on the robot's left.
  const Vec2 heading(std::cos(s.startLeft.yaw), std::sin(s.startLeft.yaw));
  const Vec2 d = s.startLeft.xy - s.startRight.xy;
  EXPECT_GT(heading.x() * d.y() - heading.y() * d.x(), 0.0);
  // The goal's centre is on walkable ground within one step of some level, not on an obstacle.
  const float zg = map.elevation(s.goal.center);
  ASSERT_TRUE(ElevationMap::isGround(zg));
  const viz::ColourScale walkable = viz::autoHeightScale(map);
  EXPECT_TRUE(std::isnan(walkable.obstacleAbove) || zg <= walkable.obstacleAbove + 1e-6);
  // The start is not in the goal already.
  EXPECT_FALSE(s.goal.contains(s.startLeft.xy));
  EXPECT_FALSE(s.goal.contains(s.startRight.xy));
  // Round trip through the writer.
  const Scenario again = parseScenario(toYaml(s), "round trip");
  EXPECT_EQ(again.patches.size(), s.patches.size());
}

TEST_P(ScenarioFile, Renders) {
  const Scenario s = loadScenario(GetParam().string());
  const ElevationMap map = buildElevationMap(s);
  const fs::path dir = test::tempDir("wos_test_viz");
  fs::create_directories(dir);
  for (bool clearance : {false, true}) {
    viz::ScenarioPictureOptions o;
    o.clearance = clearance;
    o.layout.targetMapPixels = 300;
    const viz::MapPainter p = viz::paintScenario(s, map, o);
    const fs::path out = dir / (s.name + (clearance ? "_clearance.png" : ".png"));
    p.save(out.string());
    EXPECT_GT(fs::file_size(out), 1000u);
  }
}

INSTANTIATE_TEST_SUITE_P(Data, ScenarioFile, ::testing::ValuesIn(scenarioFiles()),
                         [](const auto& p) { return p.param.stem().string(); });

}  // namespace
}  // namespace wos
