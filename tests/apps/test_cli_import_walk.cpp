// The imported worlds walked end to end (issue 15's target, docs/terrain.md "Walking an imported
// world"): a stairs height map (16-bit PNG), a noisy depth-camera PLY cloud of the same stairs
// and an STL of Spacious, each imported by `wos import ... --scenario-out`, then planned and
// walked in MuJoCo by `wos walk` with its defaults and a fixed iteration budget (the simulated
// ground is the imported map's boxes) at friction 0.5; the walk must be a good walk (summary.json's
// `success`: the goal reached and every strict criterion of docs/simulation.md "A good walk" met).
// Label "slow".
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "import_worlds.hpp"
#include "wos_test_cli.hpp"
#include "wos_test_temp.hpp"

namespace wos {
namespace {

namespace fs = std::filesystem;

fs::path dir() {
  return test::tempDir("wos_test_cli_import_walk");
}

// The path in single quotes, for the shell.
std::string q(const fs::path& p) {
  return test::shellQuoted(p.string());
}

const std::string kSpacious = std::string(WOS_SOURCE_DIR) + "/data/scenarios/spacious.yaml";
// The stairs world's start stance and goal (itest::stairsWorld()).
const std::string kStairsStart = " --start 0.5 1.6 0 0.5 1.4 0 --goal 3.4 1.5";

// `wos walk` with its defaults but an iteration budget of about its 1 s (30,000 iterations of the
// recommended planner), so that the plan, and so the walk, is the same on every machine and
// load: with the wall-time budget the plan varies, and 1 in 10 of the noisy cloud's plans
// (measured over seeds 1..10 with this budget) has a landing catch the cloud's jagged riser
// (docs/terrain.md, "Walking an imported world").
nlohmann::json walk(const fs::path& scenario, const fs::path& run) {
  fs::remove_all(run);
  EXPECT_EQ(test::runWos("walk " + q(scenario) +
                         " --friction 0.5 --iterations 30000 --no-video -o " + q(run)),
            0)
      << scenario;
  std::ifstream in(run / "summary.json");
  EXPECT_TRUE(in.good()) << run;
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json::object();
}

void expectGoodWalk(const nlohmann::json& s, const std::string& what) {
  ASSERT_TRUE(s.contains("success")) << what;
  EXPECT_TRUE(s["success"].get<bool>()) << what << ": " << s.dump(1);
  EXPECT_FALSE(s["fell"].get<bool>()) << what;
}

TEST(CliImportWalk, StairsHeightMapIsWalkedToTheGoal) {
  const fs::path yaml = itest::writeStairsHeightmap(dir());
  const fs::path scenario = dir() / "stairs-png.yaml";
  ASSERT_EQ(test::runWos("import heightmap " + q(yaml) + " -o " + q(dir() / "stairs-png.json") +
                         " --scenario-out " + q(scenario) + kStairsStart),
            0);
  expectGoodWalk(walk(scenario, dir() / "walk-png"), "height map");
}

TEST(CliImportWalk, NoisyDepthCameraCloudOfTheStairsIsWalkedToTheGoal) {
  const fs::path ply = itest::writeStairsPly(dir());
  const fs::path scenario = dir() / "stairs-cloud.yaml";
  ASSERT_EQ(
      test::runWos("import cloud " + q(ply) + " -o " + q(dir() / "stairs-cloud.json") +
                   " --bounds 0 0 4 3 --snap-levels --scenario-out " + q(scenario) + kStairsStart),
      0);
  expectGoodWalk(walk(scenario, dir() / "walk-cloud"), "cloud");
}

TEST(CliImportWalk, SpaciousMeshIsWalkedToTheGoal) {
  const fs::path stl = itest::writeSpaciousStl(dir(), kSpacious);
  const fs::path scenario = dir() / "spacious-mesh.yaml";
  ASSERT_EQ(test::runWos("import mesh " + q(stl) + " -o " + q(dir() / "spacious-mesh.json") +
                         " --scenario-out " + q(scenario) +
                         " --start 0.1 7.4 -1.571 -0.1 7.4 -1.571 --goal -0.4 0.9"),
            0);
  expectGoodWalk(walk(scenario, dir() / "walk-mesh"), "mesh");
}

TEST(CliImportWalk, ScenarioOutNeedsAStartOnKnownGround) {
  const fs::path yaml = itest::writeStairsHeightmap(dir());
  const std::string base =
      "import heightmap " + q(yaml) + " -o " + q(dir() / "s.json") + " --scenario-out ";
  EXPECT_EQ(test::runWos(base + q(dir() / "s.yaml") + " --goal 3.4 1.5"), 1);  // no --start
  // The height map's nodata corner (x > 3.6, y < 0.4) is unknown ground.
  EXPECT_EQ(
      test::runWos(base + q(dir() / "s.yaml") + " --start 3.8 0.3 0 3.8 0.1 0 --goal 3.4 1.5"), 1);
  EXPECT_FALSE(fs::exists(dir() / "s.yaml"));
  EXPECT_EQ(
      test::runWos("import heightmap " + q(yaml) + " -o " + q(dir() / "s.json") + kStairsStart),
      1);  // --start without --scenario-out
}

}  // namespace
}  // namespace wos
