// The parts of `wos bench robustness` that need no simulation: shards of a campaign, the
// bisection on a push's impulse, the pushed step, and the tables and plot rebuilt from the JSON
// lines of several shards.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "robustness.hpp"
#include "wos/core/angles.hpp"
#include "wos/core/error.hpp"
#include "wos_test_temp.hpp"

namespace wos::cli {
namespace {

namespace fs = std::filesystem;

TEST(Robustness, ShardsPartitionTheCampaign) {
  EXPECT_EQ(parseShard("1/3").index, 1u);
  EXPECT_EQ(parseShard("1/3").count, 3u);
  EXPECT_EQ(parseShard("0/1").count, 1u);
  for (const char* bad : {"3/3", "1", "a/b", "-1/2", "1/0", "1/2x", ""})
    EXPECT_THROW(parseShard(bad), InputError) << bad;
  const std::vector<std::string> sweeps{"friction", "push"};
  const std::vector<std::size_t> plans{3, 2};
  const std::vector<RobustnessRun> all = campaignRuns(sweeps, plans, Shard{});
  ASSERT_EQ(all.size(), 3 * 5 + 2 * 12u);
  for (std::size_t k = 0; k < all.size(); ++k) EXPECT_EQ(all[k].index, k);
  EXPECT_EQ(all[0].sweep, "friction");
  EXPECT_EQ(all[5].plan, 1u);  // plan by plan, point by point
  EXPECT_EQ(all[5].point, 0u);
  EXPECT_EQ(all.back().sweep, "push");
  EXPECT_EQ(all.back().point, 11u);
  std::set<std::size_t> seen;
  std::size_t total = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    for (const RobustnessRun& r : campaignRuns(sweeps, plans, Shard{i, 4})) {
      EXPECT_EQ(r.index % 4, i);
      EXPECT_EQ(r.sweep, all[r.index].sweep);
      EXPECT_EQ(r.point, all[r.index].point);
      EXPECT_EQ(r.plan, all[r.index].plan);
      seen.insert(r.index);
      ++total;
    }
  }
  EXPECT_EQ(total, all.size());
  EXPECT_EQ(seen.size(), all.size());
}

TEST(Robustness, SweepsParseInRunOrder) {
  EXPECT_EQ(parseSweeps("push,friction"), (std::vector<std::string>{"friction", "push"}));
  EXPECT_EQ(parseSweeps("all").size(), 6u);
  EXPECT_THROW(parseSweeps("gravity"), InputError);
  EXPECT_THROW(parseSweeps(""), InputError);
  EXPECT_EQ(sweepPoints("friction").size(), 5u);
  EXPECT_EQ(sweepPoints("contact").size(), 4u);
  EXPECT_EQ(sweepPoints("model-error").size(), 5u);
  EXPECT_EQ(sweepPoints("sensing").size(), 2u);
  EXPECT_EQ(sweepPoints("variants").size(), 3u);
  EXPECT_EQ(pushCases().size(), 12u);
  pipeline::WalkLoopOptions o;
  sweepPoints("contact")[2].apply(o);
  EXPECT_DOUBLE_EQ(o.contact.solref[0], 0.02);
  EXPECT_DOUBLE_EQ(o.contact.impratio, 10.0);
  EXPECT_DOUBLE_EQ(o.contact.solimp[0], 0.8);
  EXPECT_DOUBLE_EQ(o.contact.solimp[2], 0.002);
  sweepPoints("contact")[3].apply(o);
  EXPECT_DOUBLE_EQ(o.contact.impratio, 1.0);
  EXPECT_DOUBLE_EQ(o.contact.solimp[0], 0.9);
  sweepPoints("variants")[2].apply(o);
  EXPECT_TRUE(o.heavySoles);
  sweepPoints("friction")[4].apply(o);
  EXPECT_DOUBLE_EQ(o.frictionOverride, 0.4);
}

TEST(Robustness, BisectionFindsTheLargestSurvivedImpulse) {
  int calls = 0;
  const ImpulseBisection b = bisectImpulse(40.0, 0.5, [&](double i) {
    ++calls;
    return i <= 12.3;
  });
  EXPECT_DOUBLE_EQ(b.survived, 12.0);
  EXPECT_DOUBLE_EQ(b.firstFall, 12.5);
  EXPECT_FALSE(b.censored);
  EXPECT_FALSE(b.fallsUnpushed);
  ASSERT_FALSE(b.trials.empty());
  EXPECT_DOUBLE_EQ(b.trials.front().first, 40.0);
  EXPECT_EQ(static_cast<int>(b.trials.size()), calls);
  EXPECT_LE(calls, 8);  // 40, then 7 halvings of 80 grid steps
  for (const auto& [impulse, survived] : b.trials) {
    EXPECT_EQ(survived, impulse <= 12.3) << impulse;
    EXPECT_DOUBLE_EQ(impulse / 0.5, std::round(impulse / 0.5));  // on the grid
  }
  // Everything survived: the top of the range, censored, one trial.
  const ImpulseBisection all = bisectImpulse(40.0, 0.5, [](double) { return true; });
  EXPECT_TRUE(all.censored);
  EXPECT_DOUBLE_EQ(all.survived, 40.0);
  EXPECT_EQ(all.trials.size(), 1u);
  // Below one grid step: 0 survived, 0.5 fell; 0 is tried (nothing above it was survived).
  const ImpulseBisection small = bisectImpulse(40.0, 0.5, [](double i) { return i < 0.3; });
  EXPECT_DOUBLE_EQ(small.survived, 0.0);
  EXPECT_DOUBLE_EQ(small.firstFall, 0.5);
  EXPECT_FALSE(small.fallsUnpushed);
  EXPECT_DOUBLE_EQ(small.trials.back().first, 0.0);
  // Falls with no push at all.
  const ImpulseBisection none = bisectImpulse(40.0, 0.5, [](double) { return false; });
  EXPECT_TRUE(none.fallsUnpushed);
  EXPECT_DOUBLE_EQ(none.survived, 0.0);
  EXPECT_THROW(bisectImpulse(40.0, 0.0, [](double) { return true; }), std::invalid_argument);
  EXPECT_THROW(bisectImpulse(0.4, 0.5, [](double) { return true; }), std::invalid_argument);
}

FootstepPlan planAt(const std::vector<double>& heights) {
  FootstepPlan p;
  for (std::size_t i = 0; i < heights.size(); ++i) {
    Footstep f;
    f.foot = i % 2 == 0 ? Foot::Left : Foot::Right;
    f.position = Vec3(0.2 * static_cast<double>(i), 0.0, heights[i]);
    p.footsteps.push_back(f);
  }
  for (std::size_t k = 0; k + 2 < heights.size(); ++k) {
    SwingTrajectory s;
    s.from = p.footsteps[k];
    s.to = p.footsteps[k + 2];
    p.steps.push_back(s);
  }
  return p;
}

TEST(Robustness, SupportMarginIsTheDistanceToTheSolesFarthestPoint) {
  const Vec2 c(1.0, 2.0);
  // A sole along the world's x: 0.125 ahead, 0.065 to the side.
  EXPECT_NEAR(supportMargin(c, c, 0.0, 0.125, 0.065, Vec2(1, 0)), 0.125, 1e-12);
  EXPECT_NEAR(supportMargin(c, c, 0.0, 0.125, 0.065, Vec2(0, -1)), 0.065, 1e-12);
  EXPECT_NEAR(supportMargin(c + Vec2(0.0, 0.02), c, 0.0, 0.125, 0.065, Vec2(0, -1)), 0.085, 1e-12);
  EXPECT_NEAR(supportMargin(c + Vec2(0.0, -0.1), c, 0.0, 0.125, 0.065, Vec2(0, -1)), -0.035, 1e-12);
  // Turned by 90 degrees, its length lies along the world's y.
  EXPECT_NEAR(supportMargin(c, c, 0.5 * kPi, 0.125, 0.065, Vec2(0, 1)), 0.125, 1e-12);
  // Diagonally, the farthest point is a corner.
  const Vec2 d = Vec2(1, 1).normalized();
  EXPECT_NEAR(supportMargin(c, c, 0.0, 0.125, 0.065, d), (0.125 + 0.065) / std::sqrt(2.0), 1e-12);
}

TEST(Robustness, LipmPushBoundIsWhereTheDcmEndsThePushOnTheEdge) {
  const double m = 38.0, w = 3.6, T = 0.1, margin = 0.08;
  const double bound = lipmPushBound(margin, m, w, T);
  // A short push: m omega margin; a longer one is helped by the ZMP at the edge meanwhile.
  EXPECT_NEAR(lipmPushBound(margin, m, w, 1e-6), m * w * margin, 1e-4);
  EXPECT_GT(bound, m * w * margin);
  EXPECT_EQ(lipmPushBound(0.0, m, w, T), 0.0);
  EXPECT_EQ(lipmPushBound(-0.01, m, w, T), 0.0);
  EXPECT_THROW(lipmPushBound(margin, 0.0, w, T), std::invalid_argument);
  EXPECT_THROW(lipmPushBound(std::nan(""), m, w, T), std::invalid_argument);
  EXPECT_THROW(lipmPushBound(margin, m, w, -1.0), std::invalid_argument);
  // The pendulum integrated: CoM c, ZMP held at the edge z = margin, pushed by F = I / T from
  // rest at 0 (so its DCM starts `margin` behind the edge). At the bound the DCM ends the push
  // on the edge; 2 % more and it ends beyond it and diverges; 2 % less and it comes back.
  const auto dcmAfter = [&](double impulse, double until) {
    double c = 0.0, v = 0.0;
    const double dt = 1e-5, f = impulse / T;
    for (double t = 0.0; t < until; t += dt) {
      const double a = w * w * (c - margin) + (t < T ? f / m : 0.0);
      v += a * dt;
      c += v * dt;
    }
    return c + v / w;
  };
  EXPECT_NEAR(dcmAfter(bound, T), margin, 2e-4);
  EXPECT_GT(dcmAfter(1.02 * bound, 1.0), margin + 0.005);
  EXPECT_LT(dcmAfter(0.98 * bound, 1.0), margin - 0.005);
}

TEST(Robustness, PushedStepIsTheNthOrTheFirstStepUpFromIt) {
  EXPECT_EQ(pushStep(planAt({0, 0, 0, 0, 0, 0, 0, 0}), 4), 3u);
  EXPECT_EQ(pushStep(planAt({0, 0, 0, 0}), 4), 1u);  // shorter: the last step
  // Step k goes from footsteps[k] to footsteps[k + 2]: the first change from the 4th step on.
  EXPECT_EQ(pushStep(planAt({0, 0, 0, 0, 0, 0, 0.08, 0.08, 0.16, 0.16}), 4), 4u);
  EXPECT_THROW(pushStep(planAt({0, 0}), 4), std::invalid_argument);
}

nlohmann::json walkRecordOf(std::size_t index, const std::string& point, bool fell, bool goal,
                            double p99) {
  return {{"sweep", "friction"},
          {"run_index", index},
          {"point", point},
          {"parameters", {{"friction", 0.6}}},
          {"plan_set", "stored"},
          {"scenario", "rod"},
          {"seed", static_cast<int>(index) + 1},
          {"planned", true},
          {"success", false},
          {"reached_goal", goal},
          {"fell", fell},
          {"fall_reason", fell ? "the waist dropped too low above the feet" : ""},
          {"steps_taken", 17},
          {"steps_planned", 17},
          {"quality",
           {{"flights", fell ? 2 : 0},
            {"max_stance_slip_m", 0.0117},
            {"peak_foot_force_over_weight", 2.78},
            {"friction_ratio_p99", p99},
            {"riser_contact_time_s", 0.0},
            {"max_torque_over_limit", 1.0},
            {"max_speed_over_limit", 1.99},
            {"max_speed_joint", "L_KNEE_P"}}}};
}

nlohmann::json pushRecordOf(std::size_t index, const std::string& direction, double phase,
                            double survived) {
  nlohmann::json r = walkRecordOf(index, direction, false, false, 0.1);
  r["sweep"] = "push";
  r["scenario"] = "spacious";
  r["seed"] = 4;
  r["parameters"] = {{"direction", direction}, {"phase", phase},          {"terrain", "flat"},
                     {"push_step", 4},         {"support_foot", "right"}, {"push_start_s", 5.2}};
  r["survived_impulse_ns"] = survived;
  r["first_fall_impulse_ns"] = survived + 0.5;
  r["first_fall_reason"] = "a part other than the feet touched the world";
  r["censored"] = false;
  r["falls_unpushed"] = false;
  r["trials"] = nlohmann::json::array({{{"impulse_ns", 40.0}, {"survived", false}}});
  return r;
}

TEST(Robustness, TablesRebuildFromTheJsonLinesOfShards) {
  const fs::path dir = test::tempDir("wos_test_robustness_tables");
  // Two shards' files, records out of order.
  {
    std::ofstream a(dir / "s0.jsonl"), b(dir / "s1.jsonl");
    a << walkRecordOf(2, "mu=0.6", true, false, 0.48).dump() << "\n"
      << pushRecordOf(10, "+x", 0.25, 12.5).dump() << "\n\n";
    b << walkRecordOf(1, "mu=0.6", false, true, 0.2).dump() << "\n"
      << walkRecordOf(0, "mu=1", false, true, 0.18).dump() << "\n"
      <<
        [] {
          nlohmann::json r = pushRecordOf(11, "-y", 0.75, 7.0);
          r["lipm_bound"] = {{"impulse_ns", 10.0}, {"dcm_margin_m", 0.06}};
          return r;
        }()
            .dump()
      << "\n";
  }
  std::vector<nlohmann::json> records;
  readJsonLines({(dir / "s0.jsonl").string(), (dir / "s1.jsonl").string()}, "--tables",
                [&](const nlohmann::json& j) { records.push_back(j); });
  ASSERT_EQ(records.size(), 5u);
  const std::string md = robustnessTables(records);
  // Summary by point, in run order: mu=1 (run 0) before mu=0.6 (runs 1, 2).
  const std::size_t mu1 =
      md.find("| mu=1 | 1 | 1 | 0 | 0 | 0 | 11.7 / 11.7 | 2.78 / 2.78 | 0.18 / 0.18 | 0 |");
  const std::size_t mu06 =
      md.find("| mu=0.6 | 2 | 1 | 0 | 1 | 1 | 11.7 / 11.7 | 2.78 / 2.78 | 0.34 / 0.48 | 0 |");
  EXPECT_NE(mu1, std::string::npos) << md;
  EXPECT_NE(mu06, std::string::npos) << md;
  EXPECT_LT(mu1, mu06);
  EXPECT_NE(md.find("| Rod | 3 | mu=0.6 | 17 / 17 | no (fell: the waist dropped too low above the "
                    "feet) | no | 2 |"),
            std::string::npos)
      << md;
  // The push grid: one row per direction, "not run" where a phase has no record.
  EXPECT_NE(md.find("| Spacious 4 | flat | 4 | +x | 12.5 | not run | not run |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| Spacious 4 | flat | 4 | -y | not run | not run | 7.0 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("13.0 (a part other than the feet touched the world)"), std::string::npos)
      << md;
  // The LIPM bounds: the survived impulse's share where a record has one, "-" where not.
  EXPECT_NE(md.find("| Spacious 4 | right | -y | not run | not run | 10.0 (70 %) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| Spacious 4 | right | +x | - | not run | not run |"), std::string::npos)
      << md;
  // The same records in another order give the same tables.
  std::reverse(records.begin(), records.end());
  EXPECT_EQ(robustnessTables(records), md);
  // The plot of the push records.
  const fs::path png = dir / "impulse.png";
  fs::remove(png);
  EXPECT_TRUE(drawImpulsePlot(records, png.string()));
  ASSERT_TRUE(fs::exists(png));
  std::ifstream in(png, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_FALSE(
      drawImpulsePlot({walkRecordOf(0, "mu=1", false, true, 0.1)}, (dir / "none.png").string()));
  EXPECT_FALSE(fs::exists(dir / "none.png"));
}

}  // namespace
}  // namespace wos::cli
