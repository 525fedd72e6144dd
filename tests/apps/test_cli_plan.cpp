// `wos plan SCENARIO -o plan.json [--png plan.png] [--tree]` end to end: exit codes, plan.json,
// the picture's existence and size, bad input.
#include <cairo.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const std::string kSpacious = std::string(WOS_SOURCE_DIR) + "/data/scenarios/spacious.yaml";

fs::path tempDir() {
  const fs::path dir = fs::temp_directory_path() / "wos_test_cli_plan";
  fs::create_directories(dir);
  return dir;
}

// Runs `wos ARGS` (output discarded) and returns its exit code.
int wos(const std::string& args) {
  const std::string cmd = std::string("'") + WOS_BINARY + "' " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Width and height of a PNG file (0, 0 if it cannot be read).
std::pair<int, int> pngSize(const fs::path& p) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(p.c_str());
  std::pair<int, int> size{0, 0};
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS)
    size = {cairo_image_surface_get_width(s), cairo_image_surface_get_height(s)};
  cairo_surface_destroy(s);
  return size;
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

TEST(CliPlan, BadArgumentsExitWithOne) {
  const std::string out = " -o '" + (tempDir() / "bad.json").string() + "'";
  EXPECT_EQ(wos("plan '" + kSpacious + "' --criterion fastest" + out), 1);
  EXPECT_EQ(wos("plan /nonexistent.yaml" + out), 1);
  EXPECT_EQ(wos("plan '" + kSpacious + "' --set no_such_key=1" + out), 1);
  EXPECT_EQ(wos("plan '" + kSpacious + "' --set primitive_attempts=0" + out), 1);
}

}  // namespace
