// `wos plan SCENARIO -o plan.json [--png plan.png] [--tree]` end to end: exit codes, plan.json,
// the picture's existence and size, bad input.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "wos/terrain/map_io.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos_test_cli.hpp"
#include "wos_test_png.hpp"
#include "wos_test_temp.hpp"

namespace wos {
namespace {

namespace fs = std::filesystem;

const std::string kSpacious = std::string(WOS_SOURCE_DIR) + "/data/scenarios/spacious.yaml";

fs::path tempDir() {
  return test::tempDir("wos_test_cli_plan");
}

int wos(const std::string& args) {
  return test::runWos(args);
}

using test::pngSize;

// A band of unknown cells (infeasible off-line) across Spacious' room, y in [4.0, 4.3) m: it cuts
// the start off from the goal.
void cutAcrossSpacious(ElevationMap& m) {
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = m.index(Vec2(0, 4.0)).iy; iy < m.index(Vec2(0, 4.3)).iy; ++iy)
      m.set({ix, iy}, ElevationMap::kUnknown);
}

TEST(CliPlan, WritesThePlanAndItsPictureWithTheTree) {
  const fs::path json = tempDir() / "plan.json", png = tempDir() / "plan.png";
  fs::remove(json);
  fs::remove(png);
  // An iteration budget (the time budget is far larger), so the outcome is deterministic.
  ASSERT_EQ(wos("plan '" + kSpacious + "' --iterations 20000 --budget 600 --seed 1 -o '" +
                json.string() + "' --png '" + png.string() + "' --tree"),
            0);
  ASSERT_TRUE(fs::exists(json));
  std::ifstream in(json);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"success\": true"), std::string::npos);
  EXPECT_NE(text.find("\"tree\""), std::string::npos);
  const auto [w, h] = pngSize(png);
  EXPECT_GT(w, 400);
  EXPECT_GT(h, 300);
}

TEST(CliPlan, WeightedAStarPicture) {
  const fs::path json = tempDir() / "astar.json", png = tempDir() / "astar.png";
  fs::remove(png);
  ASSERT_EQ(wos("plan '" + kSpacious + "' --planner astar --weight 5 --budget 60 -o '" +
                json.string() + "' --png '" + png.string() + "'"),
            0);
  EXPECT_GT(pngSize(png).first, 400);
}

TEST(CliPlan, UnreachableGoalAtOnceAndNamedParameterSets) {
  // A band of unknown cells (infeasible off-line) across Spacious cuts the goal off: the
  // reachability analysis proves it before any iteration, under the whole 600 s budget.
  const Scenario sc = loadScenario(kSpacious);
  ElevationMap m = buildElevationMap(sc);
  cutAcrossSpacious(m);
  const fs::path dir = tempDir();
  saveElevationMap(m, (dir / "cut.json").string());
  const fs::path json = dir / "cut_plan.json";
  ASSERT_EQ(wos("plan '" + kSpacious + "' --budget 600 --map '" + (dir / "cut.json").string() +
                "' -o '" + json.string() + "'"),
            2);
  std::ifstream in(json);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"status\": \"exhausted\""), std::string::npos);
  EXPECT_NE(text.find("\"iterations\": 0,"), std::string::npos);
  EXPECT_NE(text.find("unreachable"), std::string::npos);
  // --params takes a file or the name of a set of data/planner.
  const std::string base = "plan '" + kSpacious +
                           "' --iterations 20000 --budget 600 --seed 2 -o '" +
                           (dir / "named.json").string() + "'";
  EXPECT_EQ(wos(base + " --params recommended"), 0);
  EXPECT_EQ(wos(base + " --params paper"), 0);
  EXPECT_EQ(
      wos(base + " --params '" + std::string(WOS_SOURCE_DIR) + "/data/planner/recommended.yaml'"),
      0);
  EXPECT_EQ(wos(base + " --params no_such_set"), 1);
  // NaN passes CLI11's positive and non-negative checks: refused by the finite check (before it,
  // --eta nan exited 3, --com-height-weight nan walked, --max-sim-time nan hung on-line).
  EXPECT_EQ(wos(base + " --eta nan"), 1);
  EXPECT_EQ(wos(base + " --com-height-weight nan"), 1);
  EXPECT_EQ(wos(base + " --level-gain nan"), 1);
  EXPECT_EQ(wos(base + " --online --max-sim-time nan"), 1);
  EXPECT_EQ(wos(base + " --online --stop-planning-cap inf"), 1);
  EXPECT_EQ(wos(base + " --localization-rate nan"), 1);
  EXPECT_EQ(wos(base + " --step-adjustment-max-delay nan"), 1);
}

TEST(CliPlan, BadArgumentsExitWithOne) {
  const std::string out = " -o '" + (tempDir() / "bad.json").string() + "'";
  EXPECT_EQ(wos("plan '" + kSpacious + "' --criterion fastest" + out), 1);
  EXPECT_EQ(wos("plan /nonexistent.yaml" + out), 1);
  EXPECT_EQ(wos("plan '" + kSpacious + "' --set no_such_key=1" + out), 1);
  EXPECT_EQ(wos("plan '" + kSpacious + "' --set primitive_attempts=0" + out), 1);
}

TEST(CliWalk, BadPlanningAndSensingOptionsExitWithOne) {
  // Refused before anything runs: a budget past an hour (an unreachable goal would hang the run
  // until it), NaN, and a negative sensor seed.
  const std::string base = "walk '" + kSpacious + "' -o '" + (tempDir() / "walk").string() + "'";
  EXPECT_EQ(wos(base + " --max-budget 1e308"), 1);
  EXPECT_EQ(wos(base + " --max-budget nan"), 1);
  EXPECT_EQ(wos(base + " --sensor-seed -1"), 1);
  EXPECT_EQ(wos(base + " --early-touchdown-window nan"), 1);
  EXPECT_EQ(wos(base + " --params no_such_set"), 1);
}

TEST(CliPlan, PlansOnASavedMapFromAGivenStart) {
  // The scenario's own map, saved: the same problem. A band of unknown cells across the room
  // (unknown counts as infeasible off-line) makes the goal unreachable: exit code 2.
  const Scenario sc = loadScenario(kSpacious);
  ElevationMap m = buildElevationMap(sc);
  const fs::path dir = tempDir();
  saveElevationMap(m, (dir / "full.json").string());
  cutAcrossSpacious(m);
  saveElevationMap(m, (dir / "band.json").string());
  const std::string base = "plan '" + kSpacious + "' --iterations 20000 --budget 600 --seed 1";
  const std::string out = " -o '" + (dir / "map_plan.json").string() + "'";
  EXPECT_EQ(wos(base + " --map '" + (dir / "full.json").string() + "'" + out), 0);
  EXPECT_EQ(wos(base + " --map '" + (dir / "band.json").string() + "'" + out), 2);
  // Another start stance (2 m nearer the goal, left foot swinging first) is planned from.
  EXPECT_EQ(wos(base + " --start 0.1 5.4 -1.571 -0.1 5.4 -1.571 --swing L" + out), 0);
  std::ifstream in(dir / "map_plan.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("5.4"), std::string::npos);
  // A start off the map, a foot on top of the 1.2 m wall on the robot's left (R2: dz), NaN, a
  // malformed map: exit 1.
  EXPECT_EQ(wos(base + " --start 9.1 5.4 -1.571 8.9 5.4 -1.571" + out), 1);
  EXPECT_EQ(wos(base + " --start 0.88 7.0 -1.571 0.68 7.0 -1.571" + out), 1);
  EXPECT_EQ(wos(base + " --start nan 5.4 -1.571 -0.1 5.4 -1.571" + out), 1);
  {
    std::ofstream bad(dir / "bad_map.json");
    bad << "{\"format\": \"wos-elevation-map\", \"version\": 1}";
  }
  EXPECT_EQ(wos(base + " --map '" + (dir / "bad_map.json").string() + "'" + out), 1);
}

}  // namespace
}  // namespace wos
