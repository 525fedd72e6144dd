// `wos view` (issue 17): the replay pages of a walk, a plan and an on-line walk, loaded in
// headless Chromium (Debian's chromium, software WebGL) as a user opens them, from the file
// system. Each must load with no script error; screenshots at set times must show the robot
// where its projected pose says it is, the footsteps drawn, and motion between two instants; the
// soles as the page draws them must be where log.csv says they were, within 1 cm.
#include <cairo.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "wos_test_temp.hpp"

namespace wos {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(WOS_SOURCE_DIR) + "/data";

fs::path dir() {
  const fs::path d = test::tempDir("wos_test_view") /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int wos(const std::string& args) {
  return run("cd '" + dir().string() + "' && '" + WOS_BINARY + "' " + args + " > wos.out 2>&1");
}

// Headless Chromium on `page` with `hash`: the DOM after the scripts ran (dump) or a
// screenshot of 900 x 656 px (the 3D view is its top 900 x 600).
std::string chromium(const fs::path& page, const std::string& hash,
                     const std::string& screenshot = {}) {
  const fs::path out = dir() / "chromium.out";
  const std::string cmd =
      "timeout 120 chromium --headless --no-sandbox --use-angle=swiftshader "
      "--enable-unsafe-swiftshader --hide-scrollbars --user-data-dir='" +
      (dir() / "chromium-profile").string() +
      "' --virtual-time-budget=10000 --window-size=900,656 " +
      (screenshot.empty() ? std::string("--dump-dom") : "--screenshot='" + screenshot + "'") +
      " 'file://" + fs::absolute(page).string() + "#" + hash + "' > '" + out.string() +
      "' 2> /dev/null";
  EXPECT_EQ(run(cmd), 0) << cmd;
  return slurp(out);
}

// The data-* attributes of the page's #wos-status element.
std::map<std::string, std::string> status(const std::string& dom) {
  std::map<std::string, std::string> a;
  const std::size_t at = dom.find("id=\"wos-status\"");
  if (at == std::string::npos) return a;
  const std::size_t end = dom.find('>', at);
  const std::string tag = dom.substr(at, end - at);
  for (std::size_t p = tag.find("data-"); p != std::string::npos; p = tag.find("data-", p + 1)) {
    const std::size_t eq = tag.find("=\"", p), close = tag.find('"', eq + 2);
    if (eq == std::string::npos || close == std::string::npos) break;
    a[tag.substr(p + 5, eq - p - 5)] = tag.substr(eq + 2, close - eq - 2);
    p = close;
  }
  return a;
}

std::vector<double> numbers(const std::string& csv) {
  std::vector<double> v;
  std::stringstream ss(csv);
  std::string cell;
  while (std::getline(ss, cell, ',')) v.push_back(std::atof(cell.c_str()));
  return v;
}

// The page loaded with no script error.
void expectLoaded(const std::map<std::string, std::string>& s, const std::string& what) {
  ASSERT_EQ(s.count("ready"), 1u) << what << ": no #wos-status";
  EXPECT_EQ(s.at("ready"), "1") << what;
  EXPECT_EQ(s.at("errors"), "0") << what << ": " << (s.count("messages") ? s.at("messages") : "");
}

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint32_t> pixels;  // ARGB32
  int channel(int x, int y, int c) const {
    return static_cast<int>((pixels[static_cast<std::size_t>(y * width + x)] >> (8 * c)) & 0xff);
  }
};

Image readPng(const std::string& path) {
  Image im;
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(s);
    im.width = cairo_image_surface_get_width(s);
    im.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* d = cairo_image_surface_get_data(s);
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        im.pixels.push_back(*reinterpret_cast<const std::uint32_t*>(d + y * stride + 4 * x));
  }
  cairo_surface_destroy(s);
  return im;
}

// Mean absolute RGB difference over the (2r+1)^2 window at (x, y), and over the 3D view the
// number of pixels that differ by more than 30 in a channel.
double windowDifference(const Image& a, const Image& b, int x, int y, int r) {
  double sum = 0.0;
  int n = 0;
  for (int v = y - r; v <= y + r; ++v)
    for (int u = x - r; u <= x + r; ++u) {
      if (u < 0 || v < 0 || u >= a.width || v >= a.height) continue;
      for (int c = 0; c < 3; ++c) sum += std::abs(a.channel(u, v, c) - b.channel(u, v, c));
      ++n;
    }
  return n > 0 ? sum / (3.0 * n) : 0.0;
}
int differingPixels(const Image& a, const Image& b) {
  int n = 0;
  for (int y = 0; y < std::min(600, a.height); ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c)
        if (std::abs(a.channel(x, y, c) - b.channel(x, y, c)) > 30) {
          ++n;
          break;
        }
  return n;
}

// The pixels the `layers` (comma-separated) change in a screenshot of `page` at `hash`: the page
// with them against the page with them hidden.
int layerPixels(const fs::path& page, const std::string& hash, const std::string& layers) {
  const std::string with = (dir() / "with.png").string(),
                    without = (dir() / "without.png").string();
  chromium(page, hash, with);
  chromium(page, hash + (hash.empty() ? "" : "&") + "hide=" + layers, without);
  return differingPixels(readPng(with), readPng(without));
}

// log.csv's row stamped t (its measurements are those at t + 10 ms), by column name.
std::map<std::string, double> logRow(const fs::path& log, double t) {
  std::istringstream in(slurp(log));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream header(line);
  for (std::string n; std::getline(header, n, ',');) names.push_back(n);
  while (std::getline(in, line)) {
    const std::vector<double> v = numbers(line);
    if (v.size() != names.size() || std::abs(v[0] - t) > 1e-6) continue;
    std::map<std::string, double> row;
    for (std::size_t i = 0; i < names.size(); ++i) row[names[i]] = v[i];
    return row;
  }
  return {};
}

}  // namespace

TEST(View, AWalksReplayShowsTheRobotWhereItWasAndTheFeetWhereLogCsvSays) {
  // The first five steps of the stored Rod plan: a walk of about 9 s.
  nlohmann::json plan = nlohmann::json::parse(slurp(kData + "/plans/walks/rod_seed1.json"));
  plan["footsteps"].erase(plan["footsteps"].begin() + 7, plan["footsteps"].end());
  plan["steps"].erase(plan["steps"].begin() + 5, plan["steps"].end());
  std::ofstream(dir() / "short.json") << plan.dump();
  ASSERT_NE(wos("walk rod --plan short.json -o run"), 1) << slurp(dir() / "wos.out");
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir() / "run" / "summary.json"));
  ASSERT_FALSE(summary["fell"].get<bool>());
  ASSERT_EQ(wos("view run"), 0) << slurp(dir() / "wos.out");
  const fs::path page = dir() / "run" / "replay.html";
  ASSERT_TRUE(fs::is_regular_file(page));
  // Size: what a 60 s walk would take at this walk's bytes per second, under 20 MB.
  const double bytes = static_cast<double>(fs::file_size(page));
  const double simTime = summary["sim_time_s"].get<double>();
  const double threeJs = 0.9e6;  // three.js and the page, the same for any walk
  EXPECT_LT(threeJs + (bytes - threeJs) * 60.0 / simTime, 20e6)
      << bytes << " bytes for " << simTime << " s";

  // The soles as drawn against log.csv at three instants.
  for (const double t : {2.0, 3.5, 5.0}) {
    const auto s = status(chromium(page, "t=" + std::to_string(t)));
    expectLoaded(s, "walk replay");
    // Reported, not asserted (wall time): from the page's start to its first frame drawn.
    if (s.count("ready-ms") != 0)
      std::cout << "replay drawn after " << s.at("ready-ms") << " ms (script start, JSON, scene, "
                << "first frame: " << (s.count("timings-ms") ? s.at("timings-ms") : "") << ")\n";
    const auto row = logRow(dir() / "run" / "log.csv", t - 0.01);
    ASSERT_FALSE(row.empty()) << t;
    const std::vector<double> left = numbers(s.at("left-sole")),
                              right = numbers(s.at("right-sole"));
    ASSERT_EQ(left.size(), 3u);
    ASSERT_EQ(right.size(), 3u);
    const double dl = std::hypot(left[0] - row.at("left_x"), left[1] - row.at("left_y"),
                                 left[2] - row.at("left_z"));
    const double dr = std::hypot(right[0] - row.at("right_x"), right[1] - row.at("right_y"),
                                 right[2] - row.at("right_z"));
    EXPECT_LT(dl, 0.01) << "left sole at t = " << t;
    EXPECT_LT(dr, 0.01) << "right sole at t = " << t;
  }

  // Screenshots from a fixed camera beside the robot at t = 3 s: the robot's pixels are where
  // the page projects its pelvis, and one second later the picture has changed.
  const auto row = logRow(dir() / "run" / "log.csv", 2.99);
  const double cx = row.at("com_true_x"), cy = row.at("com_true_y"), cz = row.at("com_true_z");
  const std::string camera = "eye=" + std::to_string(cx - 1.6) + "," + std::to_string(cy - 2.0) +
                             "," + std::to_string(cz + 0.8) + "&target=" + std::to_string(cx) +
                             "," + std::to_string(cy) + "," + std::to_string(cz);
  const std::string at3 = (dir() / "t3.png").string(), none = (dir() / "t3_norobot.png").string(),
                    at4 = (dir() / "t4.png").string();
  const auto s3 = status(chromium(page, "t=3&" + camera));
  expectLoaded(s3, "walk replay, fixed camera");
  chromium(page, "t=3&" + camera, at3);
  chromium(page, "t=3&hide=robot&" + camera, none);
  chromium(page, "t=4&" + camera, at4);
  const Image a = readPng(at3), b = readPng(none), c = readPng(at4);
  ASSERT_EQ(a.width, 900);
  ASSERT_EQ(b.width, 900);
  ASSERT_EQ(c.width, 900);
  const std::vector<double> px = numbers(s3.at("pelvis-px"));
  ASSERT_EQ(px.size(), 2u);
  ASSERT_GT(px[0], 0.0);
  ASSERT_GT(px[1], 0.0);
  EXPECT_GT(windowDifference(a, b, static_cast<int>(px[0]), static_cast<int>(px[1]), 4), 20.0)
      << "no robot drawn at its projected pelvis " << px[0] << ", " << px[1];
  EXPECT_GT(differingPixels(a, c), 2000) << "t = 3 s and t = 4 s look the same";
}

TEST(View, APlansReplayDrawsItsFootsteps) {
  ASSERT_EQ(wos("view '" + kData + "/plans/walks/rod_seed1.json' --scenario rod -o plan.html"), 0)
      << slurp(dir() / "wos.out");
  const fs::path page = dir() / "plan.html";
  expectLoaded(status(chromium(page, "")), "plan replay");
  EXPECT_GT(layerPixels(page, "", "planned,swings"), 1000) << "no footsteps drawn";
}

TEST(View, AnOnlineWalksReplayLoadsWithItsMapAndReplans) {
  ASSERT_NE(wos("walk corridor --online --max-sim-time 4 -o online"), 1)
      << slurp(dir() / "wos.out");
  ASSERT_EQ(wos("view online -o online.html"), 0) << slurp(dir() / "wos.out");
  const fs::path page = dir() / "online.html";
  const std::string dom = chromium(page, "t=3");
  expectLoaded(status(dom), "on-line replay");
  EXPECT_NE(dom.find("data-layer=\"map\""), std::string::npos) << "no map layer";
  const std::string html = slurp(page);
  EXPECT_NE(html.find("\"kind\":\"replan\""), std::string::npos) << "no replan on the timeline";
  EXPECT_GT(layerPixels(page, "t=3", "map"), 1000) << "no map drawn";
}

TEST(View, BadInputIsNamed) {
  fs::create_directories(dir() / "empty");
  EXPECT_EQ(wos("view empty"), 1);
  EXPECT_NE(slurp(dir() / "wos.out").find("summary.json"), std::string::npos)
      << slurp(dir() / "wos.out");
  EXPECT_EQ(wos("view nothing_here"), 1);
  EXPECT_EQ(wos("view '" + kData + "/plans/walks/rod_seed1.json' -o p.html"), 1);
  EXPECT_NE(slurp(dir() / "wos.out").find("--scenario"), std::string::npos);
}

}  // namespace wos
