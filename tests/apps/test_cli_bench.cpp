// `wos bench walk --plans DIR -o walks.jsonl --table walks.md` end to end: one JSON line per
// stored plan, the Markdown table, bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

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
  EXPECT_NE(md.find("| Rod | 7 | 2 | no | no | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("0 of 1 walks reach the goal"), std::string::npos) << md;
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
