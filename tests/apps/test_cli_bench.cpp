// `wos bench plan` and `wos bench walk --plans DIR -o walks.jsonl --table walks.md` end to end:
// one JSON line per run or stored plan, the Markdown tables, shards and merging, bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "wos_test_cli.hpp"
#include "wos_test_temp.hpp"

namespace wos {
namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The first `steps` steps of a stored Rod plan (short enough for the sanitizer build): the walk
// ends standing, short of the goal.
void writeShortRodPlan(const fs::path& path, std::size_t steps) {
  std::ifstream in(std::string(WOS_SOURCE_DIR) + "/data/plans/walks/rod_seed1.json");
  nlohmann::json j = nlohmann::json::parse(in);
  j["steps"].erase(j["steps"].begin() + static_cast<std::ptrdiff_t>(steps), j["steps"].end());
  j["footsteps"].erase(j["footsteps"].begin() + static_cast<std::ptrdiff_t>(steps + 2),
                       j["footsteps"].end());
  std::ofstream(path) << j.dump();
}

std::vector<nlohmann::json> readLines(const fs::path& p) {
  std::vector<nlohmann::json> out;
  std::istringstream in(readText(p));
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(CliBench, PlanCampaignShardsMergeIntoTheTable) {
  // Iteration budgets (the time budget is far larger): the outcomes are deterministic.
  const fs::path dir = test::tempDir("wos_test_cli_bench_plan");
  const std::string base =
      "bench plan --scenarios spacious --criteria steps --budgets 600 --iterations 20000 --runs 3 "
      "--set sample_reachable=1";
  const auto out = [&](const std::string& name) {
    return " -o '" + (dir / (name + ".jsonl")).string() + "' --table '" +
           (dir / (name + ".md")).string() + "'";
  };
  ASSERT_EQ(test::runWos(base + " --jobs 2" + out("all")), 0);
  const auto all = readLines(dir / "all.jsonl");
  ASSERT_EQ(all.size(), 3u);
  std::set<int> seeds;
  for (const auto& r : all) {
    EXPECT_EQ(r["scenario"], "spacious");
    EXPECT_EQ(r["criterion"], "steps");
    EXPECT_EQ(r["iterations"], 20000);
    EXPECT_EQ(r["parameters"], "sample_reachable=1");
    EXPECT_TRUE(r["success"].get<bool>());
    EXPECT_GT(r["tree_size"].get<int>(), 1000);
    seeds.insert(r["seed"].get<int>());
  }
  EXPECT_EQ(seeds, (std::set<int>{1, 2, 3}));
  const std::string md = readText(dir / "all.md");
  EXPECT_NE(md.find("criterion: steps** (parameters: sample_reachable=1)"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| 3/3 |"), std::string::npos) << md;
  // Two shards hold the runs once each; merged with --from they give the same table.
  ASSERT_EQ(test::runWos(base + " --shard 0/2" + out("s0")), 0);
  ASSERT_EQ(test::runWos(base + " --shard 1/2" + out("s1")), 0);
  EXPECT_EQ(readLines(dir / "s0.jsonl").size() + readLines(dir / "s1.jsonl").size(), 3u);
  ASSERT_EQ(test::runWos("bench plan --from '" + (dir / "s0.jsonl").string() + "' '" +
                         (dir / "s1.jsonl").string() + "' --table '" +
                         (dir / "merged.md").string() + "'"),
            0);
  const std::string merged = readText(dir / "merged.md");
  // The row up to the successes (the rate depends on wall time).
  const auto row = [](const std::string& t) {
    const auto a = t.find("| *spacious*");
    if (a == std::string::npos) return std::string("no row");
    std::size_t at = a;
    for (int col = 0; col < 8 && at != std::string::npos; ++col) at = t.find('|', at + 1);
    return t.substr(a, at - a);
  };
  EXPECT_EQ(row(merged), row(md)) << merged;
  EXPECT_NE(row(md), "no row") << md;
  // Bad input: exit 1.
  EXPECT_EQ(test::runWos(base + " --shard 2/2" + out("bad")), 1);
  EXPECT_EQ(test::runWos("bench plan --scenarios nowhere --budgets 1" + out("bad")), 1);
  EXPECT_EQ(test::runWos("bench plan --criteria fastest --budgets 1" + out("bad")), 1);
  EXPECT_EQ(test::runWos("bench plan --scenarios rod --set sample_reachable=2" + out("bad")), 1);
  EXPECT_EQ(test::runWos("bench plan --from /nonexistent.jsonl" + out("bad")), 1);
}

TEST(CliBench, WalkCampaignWritesOneLinePerPlanAndTheTable) {
  const fs::path dir = test::tempDir("wos_test_cli_bench_walk");
  fs::remove_all(dir / "plans");
  fs::create_directories(dir / "plans");
  writeShortRodPlan(dir / "plans" / "rod_seed7.json", 2);
  std::ofstream(dir / "plans" / "notes.txt") << "not a plan: ignored\n";
  const fs::path jsonl = dir / "walks.jsonl", table = dir / "walks.md";
  fs::remove(jsonl);
  fs::remove(table);
  ASSERT_EQ(test::runWos("bench walk --plans '" + (dir / "plans").string() + "' -o '" +
                         jsonl.string() + "' --table '" + table.string() + "'"),
            0);
  std::ifstream in(jsonl);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const nlohmann::json r = nlohmann::json::parse(line);
  EXPECT_EQ(r["scenario"], "rod");
  EXPECT_EQ(r["seed"], 7);
  EXPECT_EQ(r["steps_planned"], 2);
  EXPECT_EQ(r["steps_taken"], 2);
  EXPECT_FALSE(r["fell"].get<bool>());
  EXPECT_FALSE(r["reached_goal"].get<bool>());  // two steps do not reach Rod's goal
  EXPECT_FALSE(r["success"].get<bool>());
  // Two steps on flat ground: the generated trajectory's ratio is the LIP's, well below 0.3.
  EXPECT_GT(r["max_gait_friction_ratio"].get<double>(), 0.0);
  EXPECT_LT(r["max_gait_friction_ratio"].get<double>(), 0.3);
  EXPECT_LE(r["friction_ratio_median"].get<double>(), r["friction_ratio_p99"].get<double>());
  EXPECT_FALSE(std::getline(in, line) && !line.empty());  // one plan, one line
  const std::string md = readText(table);
  EXPECT_NE(md.find("| Rod | 7 | 2 / 2 | no | no |"), std::string::npos) << md;
  EXPECT_NE(md.find("0 of 1 walks reach the goal with no fall; 0 of 1 succeed under the strict"),
            std::string::npos)
      << md;
  // The strict definition's figures are in the line and the table.
  ASSERT_TRUE(r.contains("quality"));
  EXPECT_EQ(r["quality"]["flights"], 0);
  EXPECT_LE(r["quality"]["max_torque_over_limit"].get<double>(), 1.0 + 1e-6);
  EXPECT_DOUBLE_EQ(r["friction"].get<double>(), 0.7);
}

TEST(CliBench, RobustnessShardWritesOneRecordAndTheTables) {
  const fs::path dir = test::tempDir("wos_test_cli_bench_robustness");
  fs::remove_all(dir / "plans");
  fs::create_directories(dir / "plans");
  writeShortRodPlan(dir / "plans" / "rod_seed7.json", 2);
  const fs::path out = dir / "out", rebuilt = dir / "rebuilt";
  fs::remove_all(out);
  fs::remove_all(rebuilt);
  // The friction sweep has 5 points on the one plan; shard 0/5 holds run 0 alone: mu = 1.
  const std::string base = "bench robustness --plans '" + (dir / "plans").string() + "'";
  ASSERT_EQ(test::runWos(base + " --sweep friction --shard 0/5 --out '" + out.string() + "'"), 0);
  const auto lines = readLines(out / "robustness.jsonl");
  ASSERT_EQ(lines.size(), 1u);
  const nlohmann::json& r = lines[0];
  EXPECT_EQ(r["sweep"], "friction");
  EXPECT_EQ(r["point"], "mu=1");
  EXPECT_EQ(r["run_index"], 0);
  EXPECT_EQ(r["shard"], "0/5");
  EXPECT_EQ(r["plan_set"], "stored");
  EXPECT_DOUBLE_EQ(r["parameters"]["friction"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(r["friction"].get<double>(), 1.0);  // the walk ran with it
  EXPECT_EQ(r["scenario"], "rod");
  EXPECT_EQ(r["seed"], 7);
  EXPECT_EQ(r["steps_taken"], 2);
  EXPECT_FALSE(r["fell"].get<bool>());
  EXPECT_FALSE(r["reached_goal"].get<bool>());
  EXPECT_FALSE(r["success"].get<bool>());
  // The strict definition's figures.
  const nlohmann::json& q = r["quality"];
  for (const char* key :
       {"flights", "max_stance_slip_m", "peak_foot_force_over_weight", "friction_ratio_p99",
        "riser_contact_time_s", "max_torque_over_limit", "max_speed_over_limit"})
    EXPECT_TRUE(q.contains(key)) << key;
  EXPECT_EQ(q["flights"], 0);
  EXPECT_LE(q["max_torque_over_limit"].get<double>(), 1.0 + 1e-6);
  const std::string md = readText(out / "robustness.md");
  EXPECT_NE(md.find("### Friction"), std::string::npos) << md;
  EXPECT_NE(md.find("| mu=1 | 1 | 0 | 0 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Rod | 7 | mu=1 | 2 / 2 | no | no | 0 |"), std::string::npos) << md;
  EXPECT_FALSE(fs::exists(out / "impulse.png"));  // no push record
  // --tables rebuilds the same tables from the JSON lines.
  ASSERT_EQ(test::runWos("bench robustness --tables '" + (out / "robustness.jsonl").string() +
                         "' --out '" + rebuilt.string() + "'"),
            0);
  EXPECT_EQ(readText(rebuilt / "robustness.md"), md);
  // A record names the options its walk ran with, not the defaults' (the sensing sweep's first
  // point is the ground truth; the default state is the estimated one).
  const fs::path sensingOut = dir / "sensing";
  fs::remove_all(sensingOut);
  ASSERT_EQ(test::runWos(base + " --sweep sensing --shard 0/2 --out '" + sensingOut.string() + "'"),
            0);
  const auto sensing = readLines(sensingOut / "robustness.jsonl");
  ASSERT_EQ(sensing.size(), 1u);
  EXPECT_EQ(sensing[0]["point"], "ground truth");
  EXPECT_EQ(sensing[0]["state"], "ground truth");
  EXPECT_TRUE(sensing[0]["stabilizer"].get<bool>());  // on by default
  EXPECT_DOUBLE_EQ(sensing[0]["swing_feedback"]["gain"].get<double>(), 2.0);
  // One bisection of the push sweep on a range of one grid step: 1 N s survived, censored.
  const fs::path pushOut = dir / "push";
  fs::remove_all(pushOut);
  ASSERT_EQ(test::runWos(base +
                         " --sweep push --push-plans rod_seed7 --max-impulse 1 --resolution 1 "
                         "--no-stabilizer --swing-feedback 1.5 --no-step-adjustment "
                         "--step-adjustment-max-delay 0.3 --localization-rate 10 --shard 0/12 "
                         "--out '" +
                         pushOut.string() + "'"),
            0);
  const auto pushes = readLines(pushOut / "robustness.jsonl");
  ASSERT_EQ(pushes.size(), 1u);
  const nlohmann::json& p = pushes[0];
  EXPECT_EQ(p["sweep"], "push");
  EXPECT_FALSE(p["stabilizer"].get<bool>());                         // --no-stabilizer
  EXPECT_DOUBLE_EQ(p["swing_feedback"]["gain"].get<double>(), 1.5);  // --swing-feedback
  EXPECT_FALSE(p["step_adjustment"]["enabled"].get<bool>());         // --no-step-adjustment
  EXPECT_DOUBLE_EQ(p["step_adjustment"]["max_delay_setting_s"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(p["relocalizations"]["rate_hz"].get<double>(), 10.0);  // --localization-rate
  EXPECT_GT(p["relocalizations"]["count"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(sensing[0]["step_adjustment"]["max_delay_setting_s"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(sensing[0]["relocalizations"]["rate_hz"].get<double>(), 30.0);
  EXPECT_EQ(sensing[0]["relocalizations"]["count"].get<int>(), 0);    // ground truth: no drift
  EXPECT_TRUE(sensing[0]["step_adjustment"]["enabled"].get<bool>());  // on by default
  EXPECT_DOUBLE_EQ(sensing[0]["step_adjustment"]["support_tilt_compensation"].get<double>(), 1.0);
  EXPECT_EQ(p["state"], "estimated");
  EXPECT_EQ(p["parameters"]["direction"], "+x");
  EXPECT_DOUBLE_EQ(p["parameters"]["phase"].get<double>(), 0.25);
  EXPECT_EQ(p["parameters"]["terrain"], "flat");
  EXPECT_EQ(p["parameters"]["push_step"], 2);  // the 4th step asked, the plan has 2
  EXPECT_GT(p["parameters"]["push_start_s"].get<double>(),
            p["parameters"]["single_support_start_s"].get<double>());
  EXPECT_DOUBLE_EQ(p["survived_impulse_ns"].get<double>(), 1.0);
  EXPECT_TRUE(p["censored"].get<bool>());
  EXPECT_EQ(p["trials"].size(), 1u);
  EXPECT_FALSE(p["fell"].get<bool>());
  EXPECT_TRUE(p["quality"].contains("peak_foot_force_over_weight"));
  // The LIPM bound from the unpushed state at the push's start: forward, the DCM lies inside
  // the sole (a positive margin below its half length), omega near IS-MPC's eta.
  ASSERT_TRUE(p["lipm_bound"].is_object()) << p.dump();
  EXPECT_GT(p["lipm_bound"]["dcm_margin_m"].get<double>(), 0.0);
  EXPECT_LT(p["lipm_bound"]["dcm_margin_m"].get<double>(), 0.25);
  EXPECT_NEAR(p["lipm_bound"]["omega_per_s"].get<double>(), 3.6, 0.3);
  EXPECT_NEAR(p["lipm_bound"]["mass_kg"].get<double>(), 38.05, 0.5);
  EXPECT_GT(p["lipm_bound"]["impulse_ns"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(pushOut / "impulse.png"));
  EXPECT_NE(readText(pushOut / "robustness.md").find("| Rod 7 | flat | 2 | +x | >= 1.0 |"),
            std::string::npos)
      << readText(pushOut / "robustness.md");
  // Bad input: exit 1, before any walk.
  const std::string o = " --out '" + (dir / "bad").string() + "'";
  EXPECT_EQ(test::runWos(base + " --sweep gravity" + o), 1);
  EXPECT_EQ(test::runWos(base + " --shard 5/5" + o), 1);
  EXPECT_EQ(test::runWos(base + " --sweep push --push-plans rod_seed99" + o), 1);
  EXPECT_EQ(test::runWos(base + " --max-impulse nan" + o), 1);
  EXPECT_EQ(test::runWos("bench robustness --plans /nonexistent/plans" + o), 1);
  std::ofstream(dir / "other.jsonl") << "{\"scenario\": \"rod\"}\n";
  EXPECT_EQ(test::runWos("bench robustness --tables '" + (dir / "other.jsonl").string() + "'" + o),
            1);
}

TEST(CliBench, WalkCampaignBadInputExitsWithOne) {
  const fs::path dir = test::tempDir("wos_test_cli_bench_bad");
  const std::string out = " -o '" + (dir / "w.jsonl").string() + "'";
  EXPECT_EQ(test::runWos("bench walk --plans /nonexistent/plans" + out), 1);
  fs::remove_all(dir / "empty");
  fs::create_directories(dir / "empty");
  EXPECT_EQ(test::runWos("bench walk --plans '" + (dir / "empty").string() + "'" + out), 1);
  fs::remove_all(dir / "broken");
  fs::create_directories(dir / "broken");
  std::ofstream(dir / "broken" / "rod_seed1.json") << "{ not json";
  EXPECT_EQ(test::runWos("bench walk --plans '" + (dir / "broken").string() + "'" + out), 1);
  fs::remove_all(dir / "unknown");
  fs::create_directories(dir / "unknown");
  writeShortRodPlan(dir / "unknown" / "atlantis_seed1.json", 2);  // no such scenario
  EXPECT_EQ(test::runWos("bench walk --plans '" + (dir / "unknown").string() + "'" + out), 1);
}

}  // namespace
}  // namespace wos
