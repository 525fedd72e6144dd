// Bad input to the `wos` command line, as an adversarial user gives it (issue 16): every case
// must exit 1 within its time limit, with the file (or option) and the field named on stderr,
// and leave every input file as it was. The cases cover the checked-number layer (NaN, huge and
// wrapping values), the output layer (an input as output, a device, an empty or too long name),
// file limits (durations, coordinates, cells, patches), map.json layers outside the map's folder
// and .npy headers, YAML keys (duplicate, not plain, misspelt), and a plan for another scenario.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "wos_test_temp.hpp"

namespace wos {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(WOS_SOURCE_DIR) + "/data";
const std::string kRod = kData + "/scenarios/rod.yaml";
const std::string kRodPlan = kData + "/plans/walks/rod_seed1.json";
const std::string kDitchPlan = kData + "/plans/walks/ditch_seed1.json";

// A folder of the test's own (ctest runs the tests of this file in parallel).
fs::path dir() {
  const fs::path d = test::tempDir("wos_test_cli_bad_input") /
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

void put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// Runs `wos ARGS` in dir() under a time limit; returns the exit code and fills `err`.
int runWos(const std::string& args, std::string& err, int seconds = 60) {
  const fs::path e = dir() / "stderr.txt";
  const std::string cmd = "cd '" + dir().string() + "' && timeout " + std::to_string(seconds) +
                          " '" + WOS_BINARY + "' " + args + " > /dev/null 2> '" + e.string() + "'";
  const int status = std::system(cmd.c_str());
  err = slurp(e);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// rod.yaml with `from` replaced by `to` (the first occurrence), written as NAME.
std::string rodWith(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = slurp(kRod);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  put(dir() / name, text);
  return name;
}

// The stored Rod plan with one change, written as NAME.
std::string rodPlanWith(const std::string& name,
                        const std::function<void(nlohmann::json&)>& change) {
  nlohmann::json j = nlohmann::json::parse(slurp(kRodPlan));
  change(j);
  put(dir() / name, j.dump());
  return name;
}

struct Case {
  std::string name;
  std::string args;                 // after `wos`, run in dir()
  std::vector<std::string> expect;  // substrings of stderr
};

void expectRefused(const Case& c, const std::vector<std::string>& inputs) {
  std::vector<std::string> before;
  for (const std::string& in : inputs) before.push_back(slurp(dir() / in));
  std::string err;
  const int rc = runWos(c.args, err);
  EXPECT_EQ(rc, 1) << c.name << ": wos " << c.args << "\n" << err;
  for (const std::string& e : c.expect)
    EXPECT_NE(err.find(e), std::string::npos) << c.name << ": '" << e << "' not in: " << err;
  for (std::size_t i = 0; i < inputs.size(); ++i)
    EXPECT_EQ(slurp(dir() / inputs[i]), before[i]) << c.name << ": " << inputs[i] << " changed";
}

TEST(CliBadInput, NumbersOnTheCommandLine) {
  for (const Case& c : std::vector<Case>{
           {"nan time limit",
            "walk '" + kRod + "' -o w --online --max-sim-time nan",
            {"--max-sim-time", "nan"}},
           {"nan feedback", "walk '" + kRod + "' -o w --swing-feedback nan", {"--swing-feedback"}},
           {"inf level gain", "walk '" + kRod + "' -o w --level-gain inf", {"--level-gain"}},
           {"nan eta", "gait '" + kRodPlan + "' -o g.json --eta nan", {"--eta"}},
           {"tiny eta", "gait '" + kRodPlan + "' -o g.json --eta 1e-300", {"eta must lie"}},
           {"huge settle", "gait '" + kRodPlan + "' -o g.json --settle 1e9", {"settle"}},
           {"negative iterations",
            "plan '" + kRod + "' -o p.json --iterations -1",
            {"--iterations", "-1"}},
           {"23-digit seed",
            "plan '" + kRod + "' -o p.json --seed 12345678901234567890123",
            {"--seed", "out of range"}},
           {"three-part shard", "bench plan --shard 0/1/2 --runs 1", {"--shard", "0/1/2"}},
           {"huge margin",
            "plan '" + kRod + "' -o p.json --set footprint_margin=1e12",
            {"footprint_margin", "at most"}},
           {"huge body", "plan '" + kRod + "' -o p.json --set r_b=1e12", {"r_b", "at most"}},
           {"huge single support",
            "plan '" + kRod + "' -o p.json --set t_ss=1e300",
            {"t_ss", "at most"}},
       })
    expectRefused(c, {});
}

TEST(CliBadInput, OutputsNeverOverwriteInputsOrDevices) {
  put(dir() / "mine.yaml", slurp(kRod));
  put(dir() / "mine.json", slurp(kRodPlan));
  fs::remove_all(dir() / "plans");  // a folder of stored plans: one of the bundled Rod
  fs::create_directories(dir() / "plans");
  put(dir() / "plans" / "rod_seed1.json", slurp(kRodPlan));
  const std::string longName(300, 'a');
  for (const Case& c : std::vector<Case>{
           {"plan onto its scenario", "plan mine.yaml -o mine.yaml", {"mine.yaml", "-o", "input"}},
           {"gait onto its plan", "gait mine.json -o mine.json", {"mine.json", "-o", "input"}},
           {"picture onto the plan", "plan mine.yaml -o same.json --png same.json", {"--png"}},
           {"picture, same file", "plan mine.yaml -o same.png --png ./same.png", {"same file"}},
           {"a device", "plan mine.yaml -o /dev/full", {"/dev/full", "not a regular file"}},
           {"empty name", "plan mine.yaml -o ''", {"-o", "empty"}},
           {"a folder", "plan mine.yaml -o .", {"-o"}},
           {"no such folder", "plan mine.yaml -o nowhere/p.json", {"folder does not exist"}},
           {"300-byte name", "plan mine.yaml -o " + longName + ".json", {"longer than 255"}},
           {"campaign onto a stored plan",
            "bench walk --plans plans -o plans/rod_seed1.json",
            {"rod_seed1.json", "--output", "input"}},
           {"campaign onto its scenario",
            "bench plan --scenarios mine.yaml --runs 1 --iterations 10 -o mine.yaml",
            {"mine.yaml", "-o", "input"}},
           {"campaign table onto its output",
            "bench plan --scenarios mine.yaml --runs 1 --iterations 10 -o c.jsonl --table c.jsonl",
            {"--table", "same file"}},
       })
    expectRefused(c, {"mine.yaml", "mine.json", "plans/rod_seed1.json"});
  EXPECT_FALSE(fs::exists(dir() / "nowhere"));
  // No temporary file is left behind by the refused or failed writes.
  for (const fs::directory_entry& e : fs::directory_iterator(dir()))
    EXPECT_EQ(e.path().filename().string().rfind(".wos-tmp-", 0), std::string::npos) << e.path();
}

// A scenario whose world is a map file (terrain.map): a missing or malformed map is named, and
// `wos show --map-out` overwrites neither the map it read nor writes a non-.json header.
TEST(CliBadInput, TerrainMapScenarios) {
  const std::string rodMap = kData + "/scenarios/rod_map.yaml";
  std::string err;
  fs::remove_all(dir() / "copy");  // from an earlier run
  ASSERT_EQ(runWos("show '" + rodMap + "' -o s.png --map-out copy/rod.json", err), 1) << err;
  fs::create_directories(dir() / "copy");
  ASSERT_EQ(runWos("show '" + rodMap + "' -o s.png --map-out copy/rod.json", err), 0) << err;
  put(dir() / "mine.yaml",
      "name: mine\nterrain: {map: copy/rod.json}\n"
      "start: {left: [-0.3, 0.1, 0], right: [-0.3, -0.1, 0]}\n"
      "goal: {center: [3.3, 0], radius: 0.5}\n");
  put(dir() / "bad.json", R"({"format": "wos-elevation-map", "version": 1, "resolution": 0.02,
    "origin": [0, 0], "cells": [10, 10], "layers": {"elevation": "../rod.elevation.npy"}})");
  put(dir() / "badmap.yaml",
      "name: b\nterrain: {map: bad.json}\n"
      "start: {left: [0.1, 0.1, 0], right: [0.1, -0.1, 0]}\n"
      "goal: {center: [0.1, 0.1], radius: 0.1}\n");
  for (const Case& c : std::vector<Case>{
           {"no such map",
            "show " + rodWith("n.yaml", "patches:", "terrain: {map: none.json}\npatches:") +
                " -o s.png",
            {"n.yaml", "terrain.map", "no such map file"}},
           {"bounds not the map's",
            "show " +
                rodWith("b.yaml", "bounds: {x: [-1.2, 4.6], y: [-2.2, 2.2]}",
                        "terrain: {map: copy/rod.json}\nbounds: {x: [-1, 4.6], y: [-2.2, 2.2]}") +
                " -o s.png",
            {"b.yaml", "bounds", "disagrees with terrain.map's bounds"}},
           {"layer outside the folder", "plan badmap.yaml -o p.json", {"bad.json", "layers"}},
           {"map-out onto its own map",
            "show mine.yaml -o s.png --map-out copy/rod.json",
            {"--map-out", "input"}},
           {"map-out not json", "show mine.yaml -o s.png --map-out m.npy", {"--map-out", ".json"}},
       })
    expectRefused(c, {"copy/rod.json", "copy/rod.elevation.npy", "mine.yaml"});
  // The copy is a world: planned on with no new flag.
  EXPECT_EQ(runWos("plan mine.yaml -o p.json --iterations 20000 --budget 30 --seed 1", err), 0)
      << err;
}

TEST(CliBadInput, ScenarioLimitsAndKeys) {
  const std::string floor = "size: [5.4, 4], height: 0, name: floor";
  for (const Case& c : std::vector<Case>{
           {"goal radius 1e308",
            "show " + rodWith("g.yaml", "radius: 0.5}", "radius: 1e308}") + " -o s.png",
            {"g.yaml", "goal.radius", "diagonal"}},
           {"1e300 patch",
            "show " + rodWith("p.yaml", floor, "size: [1e300, 4], height: 0, name: floor") +
                " -o s.png",
            {"patches[0].size"}},
           {"1e9 m floor",
            "show " + rodWith("h.yaml", floor, "size: [5.4, 4], height: 1e9, name: floor") +
                " -o s.png",
            {"patches[0].height", "1e+09"}},
           {"sliver map",
            "show " +
                rodWith("s.yaml", "bounds: {x: [-1.2, 4.6], y: [-2.2, 2.2]}",
                        "bounds: {x: [0, 4e7], y: [0, 1e-9]}") +
                " -o s.png",
            {"bounds.x"}},
           {"duplicate key",
            "show " + rodWith("d.yaml", "resolution: 0.02", "resolution: 0.02\nresolution: 5") +
                " -o s.png",
            {"d.yaml", "resolution", "duplicate"}},
           {"key not a name",
            "show " + rodWith("n.yaml", "name: rod", "? [a, b]\n: rod\nname: rod") + " -o s.png",
            {"n.yaml", "plain name"}},
           {"misspelt key",
            "show " + rodWith("m.yaml", "patches:", "patchez:") + " -o s.png",
            {"patchez", "did you mean 'patches'"}},
           {"a folder as scenario", "show . -o s.png", {"folder"}},
       })
    expectRefused(c, {});
  // 200,001 patches: refused at once, not rasterised for minutes.
  std::string text = slurp(kRod);
  const std::size_t at = text.find("patches:"), end = text.find("start:");
  std::string many = "patches:\n  - &f {center: [1.7, 0], " + floor + "}\n";
  for (int i = 0; i < 200000; ++i) many += "  - *f\n";
  put(dir() / "many.yaml", text.substr(0, at) + many + text.substr(end));
  expectRefused({"200,000 aliases", "show many.yaml -o s.png", {"100,000 patches"}}, {});
}

TEST(CliBadInput, PlanFilesWithinTheirLimits) {
  for (const Case& c : std::vector<Case>{
           {"1e7 s single support",
            "gait " +
                rodPlanWith("ss.json",
                            [](nlohmann::json& j) { j["steps"][0]["single_support"] = 1e7; }) +
                " -o g.json",
            {"ss.json", "longer than 10 s"}},
           {"negative apex",
            "gait " +
                rodPlanWith("apex.json",
                            [](nlohmann::json& j) { j["steps"][0]["apex_height"] = -5; }) +
                " -o g.json",
            {"apex.json", "apex height"}},
           {"x = 1e300",
            "gait " +
                rodPlanWith("far.json", [](nlohmann::json& j) { j["footsteps"][3]["x"] = 1e300; }) +
                " -o g.json",
            {"far.json", "10 km"}},
           {"footsteps null",
            "gait " +
                rodPlanWith("null.json", [](nlohmann::json& j) { j["footsteps"] = nullptr; }) +
                " -o g.json",
            {"null.json", "footsteps", "must be a list"}},
           {"a folder as plan", "gait . -o g.json", {"folder"}},
           {"a plan for another scenario",
            "walk '" + kRod + "' --plan '" + kDitchPlan + "' -o w",
            {"ditch_seed1.json", "start stance"}},
       })
    expectRefused(c, {});
}

// A map.json whose layers are files elsewhere, declare absurd sizes, or lie about their type.
TEST(CliBadInput, MapLayersStayInTheirFolderAndAreWhatTheySay) {
  const int nx = 290, ny = 220;
  const auto npy = [&](const std::string& file, const std::string& descr, std::size_t extra) {
    std::string h = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" +
                    std::to_string(nx) + ", " + std::to_string(ny) + "), }";
    h.append((64 - (10 + h.size() + 1) % 64) % 64, ' ');
    h.push_back('\n');
    std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
    bytes.push_back(static_cast<char>(h.size() & 0xff));
    bytes.push_back(static_cast<char>(h.size() >> 8));
    bytes += h + std::string(static_cast<std::size_t>(nx) * ny * 4 + extra, '\0');
    put(dir() / file, bytes);
  };
  const auto map = [&](const std::string& name, const nlohmann::json& cells,
                       const std::string& layer) {
    nlohmann::json j = {
        {"format", "wos-elevation-map"}, {"version", 1},   {"resolution", 0.02},
        {"origin", {-1.2, -2.2}},        {"cells", cells}, {"layers", {{"elevation", layer}}}};
    put(dir() / name, j.dump());
    return "plan '" + kRod + "' --iterations 100 -o p.json --map " + name;
  };
  npy("ok.elevation.npy", "<f4", 0);
  npy("f8.elevation.npy", "<f8', 'x': '<f4", 0);
  npy("long.elevation.npy", "<f4", 4);
  fs::create_directories(dir() / "elsewhere");
  npy("elsewhere/secret.npy", "<f4", 0);
  const nlohmann::json cells = {nx, ny};
  for (const Case& c : std::vector<Case>{
           {"a layer up and out",
            map("up.json", cells, "../elsewhere/secret.npy"),
            {"up.json", "layers.elevation", "plain file name"}},
           {"a layer in a subfolder",
            map("sub.json", cells, "elsewhere/secret.npy"),
            {"plain file name"}},
           {"an absolute layer", map("abs.json", cells, "/etc/passwd"), {"plain file name"}},
           {"4e8 cells",
            map("big.json", {20000, 20000}, "ok.elevation.npy"),
            {"big.json", "cells", "40 million"}},
           {"a planted descr",
            map("f8.json", cells, "f8.elevation.npy"),
            {"f8.elevation.npy", "header"}},
           {"trailing bytes",
            map("long.json", cells, "long.elevation.npy"),
            {"long.elevation.npy", "size"}},
       })
    expectRefused(c, {});
}

// A robot model wos cannot use is the user's file, named with the problem (exit 1, never the
// internal scene.xml), and refused before any planning or walking.
TEST(CliBadInput, RobotModelsAreNamedWithTheirProblem) {
  // `original` with `from` replaced by `to`, written as NAME in dir(); returns NAME.
  const auto variantOf = [](const std::string& original, const std::string& name,
                            const std::string& from, const std::string& to) {
    std::string text = original;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    put(dir() / name, text);
    return name;
  };
  const std::string robot = slurp(kData + "/robots/hrp4like.xml");
  const auto robotWith = [&](const std::string& name, const std::string& from,
                             const std::string& to) { return variantOf(robot, name, from, to); };
  // Profiles beside a copy of the bundled model.
  put(dir() / "hrp4like.xml", robot);
  const std::string profile = slurp(kData + "/robots/hrp4like.yaml");
  const auto profileWith = [&](const std::string& name, const std::string& from,
                               const std::string& to) {
    return variantOf(profile, name, from, to);
  };
  put(dir() / "junk.xml", "<mujoco><worldbody><body name=\"x\"></worldbody></mujoco>\n");
  fs::create_directories(dir() / "plans");
  put(dir() / "plans" / "rod_seed1.json", slurp(kRodPlan));
  for (const Case& c : std::vector<Case>{
           {"not well-formed XML", "walk rod -o w --robot junk.xml", {"junk.xml", "robot model"}},
           {"no left sole site",
            "walk rod -o w --robot " +
                robotWith("nosole.xml", "name=\"l_sole_center\"", "name=\"l_sole_centre\""),
            {"nosole.xml", "l_sole_center"}},
           {"an unlimited motor",
            "walk --plan '" + kRodPlan + "' rod -o w --robot " +
                robotWith("unlimited.xml", "ctrlrange=\"-41.65 41.65\"", ""),
            {"unlimited.xml", "control range", "line = 211"}},
           {"on-line walk", "walk rod -o w --online --robot nosole.xml", {"nosole.xml"}},
           {"walk campaign",
            "bench walk --plans plans -o w.jsonl --robot unlimited.xml",
            {"unlimited.xml", "control range"}},
           {"robustness campaign",
            "bench robustness --plans plans --out r --sweep sensing --robot junk.xml",
            {"junk.xml"}},
           {"a profile naming a missing joint",
            "walk rod -o w --robot " + profileWith("noknee.yaml", "knee: [L_KNEE_P, R_KNEE_P]",
                                                   "knee: [L_KNEE_P, R_KNEE]"),
            {"noknee.yaml", "joints.knee[1]", "'R_KNEE'", "no joint"}},
           {"a profile naming a missing foot geom",
            "walk rod -o w --online --robot " +
                profileWith("nofoot.yaml", "geoms: [l_foot]", "geoms: [l_sole_plate]"),
            {"nofoot.yaml", "feet.left.geoms[0]", "'l_sole_plate'", "no geom"}},
           {"a profile whose planner keys are wrong",
            "walk rod -o w --robot " +
                profileWith("badplanner.yaml", "\nbody:", "\nplanner: {r_bb: 0.3}\nbody:"),
            {"badplanner.yaml", "r_bb"}},
           {"a profile of a model that does not compile",
            "walk rod -o w --robot " +
                profileWith("junkmodel.yaml", "model: hrp4like.xml", "model: junk.xml"),
            {"junk.xml", "robot model"}},
       })
    expectRefused(c, {"nosole.xml", "unlimited.xml", "junk.xml", "noknee.yaml", "nofoot.yaml"});
  EXPECT_FALSE(fs::exists(dir() / "w" / "summary.json"));
}

}  // namespace
}  // namespace wos
