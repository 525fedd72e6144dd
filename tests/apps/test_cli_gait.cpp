// `wos gait PLAN.json -o gait.json --png gait.png [--scenario S.yaml]` end to end: exit codes,
// the picture's existence and size, bad input.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "wos_test_cli.hpp"
#include "wos_test_png.hpp"
#include "wos_test_temp.hpp"

namespace wos {
namespace {

namespace fs = std::filesystem;

const std::string kPlan = std::string(WOS_SOURCE_DIR) + "/data/plans/turning_stairs.json";
const std::string kRod = std::string(WOS_SOURCE_DIR) + "/data/scenarios/rod.yaml";

fs::path tempDir() {
  return test::tempDir("wos_test_cli_gait");
}

int wos(const std::string& args) {
  return test::runWos(args);
}

using test::pngSize;

TEST(CliGait, WritesTheGaitAndItsPicture) {
  const fs::path json = tempDir() / "gait.json", png = tempDir() / "gait.png";
  fs::remove(json);
  fs::remove(png);
  ASSERT_EQ(wos("gait '" + kPlan + "' -o '" + json.string() + "' --png '" + png.string() + "'"), 0);
  ASSERT_TRUE(fs::exists(json));
  ASSERT_TRUE(fs::exists(png));
  // The chart is 1000 px wide; the blank top view (squarish) stands beside it, scaled to its
  // height.
  const auto [w, h] = pngSize(png);
  EXPECT_GT(w, 1500);
  EXPECT_LT(w, 2600);
  EXPECT_GT(h, 700);
  EXPECT_LT(h, 900);
  EXPECT_GT(fs::file_size(png), 50000u);
}

TEST(CliGait, DrawsOverAScenarioMapAndAsSvg) {
  const fs::path json = tempDir() / "gait_rod.json", svg = tempDir() / "gait_rod.svg";
  fs::remove(svg);
  ASSERT_EQ(wos("gait '" + kPlan + "' -o '" + json.string() + "' --png '" + svg.string() +
                "' --scenario '" + kRod + "'"),
            0);
  std::ifstream in(svg);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_NE(text.find("<svg"), std::string::npos);
}

TEST(CliGait, BadPictureArgumentsAreBadInput) {
  const std::string out = " -o '" + (tempDir() / "bad.json").string() + "'";
  const std::string plan = "gait '" + kPlan + "'" + out;
  EXPECT_EQ(wos(plan + " --png '" + (tempDir() / "gait.jpg").string() + "'"), 1);
  EXPECT_EQ(wos(plan + " --scenario '" + kRod + "'"), 1);  // --scenario without --png
  EXPECT_EQ(
      wos(plan + " --png '" + (tempDir() / "g.png").string() + "' --scenario /nonexistent.yaml"),
      1);
  EXPECT_EQ(wos(plan + " --png /nonexistent-dir/g.png"), 1);
  EXPECT_EQ(wos("gait /nonexistent.json" + out + " --png '" + (tempDir() / "g.png").string() + "'"),
            1);
}

}  // namespace
}  // namespace wos
