// `wos plan SCENARIO -o plan.json [--png plan.png] [--tree]` end to end: exit codes, plan.json,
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

const std::string kSpacious = std::string(WOS_SOURCE_DIR) + "/data/scenarios/spacious.yaml";

fs::path tempDir() {
  return test::tempDir("wos_test_cli_plan");
}

int wos(const std::string& args) {
  return test::runWos(args);
}

using test::pngSize;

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

TEST(CliPlan, BadArgumentsExitWithOne) {
  const std::string out = " -o '" + (tempDir() / "bad.json").string() + "'";
  EXPECT_EQ(wos("plan '" + kSpacious + "' --criterion fastest" + out), 1);
  EXPECT_EQ(wos("plan /nonexistent.yaml" + out), 1);
  EXPECT_EQ(wos("plan '" + kSpacious + "' --set no_such_key=1" + out), 1);
  EXPECT_EQ(wos("plan '" + kSpacious + "' --set primitive_attempts=0" + out), 1);
}

}  // namespace
}  // namespace wos
