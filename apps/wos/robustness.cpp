#include "robustness.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>

#include "wos/core/error.hpp"
#include "wos/viz/chart.hpp"
#include "wos/viz/figure.hpp"

namespace wos::cli {

const std::vector<std::string>& robustnessSweeps() {
  static const std::vector<std::string> sweeps{"friction", "contact",  "model-error",
                                               "sensing",  "variants", "push"};
  return sweeps;
}

std::vector<std::string> parseSweeps(const std::string& text) {
  const std::vector<std::string>& all = robustnessSweeps();
  if (text == "all") return all;
  std::set<std::string> wanted;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string name = text.substr(at, comma - at);
    if (std::find(all.begin(), all.end(), name) == all.end())
      throw InputError("command line", "--sweep",
                       "unknown sweep '" + name +
                           "' (friction, contact, model-error, sensing, variants, push, all)",
                       text);
    wanted.insert(name);
    at = comma + 1;
  }
  std::vector<std::string> out;
  for (const std::string& s : all)
    if (wanted.count(s) != 0) out.push_back(s);
  return out;
}

std::vector<SweepPoint> sweepPoints(const std::string& sweep) {
  using Options = pipeline::WalkLoopOptions;
  std::vector<SweepPoint> p;
  if (sweep == "friction") {
    for (const double mu : {1.0, 0.8, 0.6, 0.5, 0.4})
      p.push_back({fmt::format("mu={}", mu), {{"friction", mu}}, [mu](Options& o) {
                     o.frictionOverride = mu;
                   }});
  } else if (sweep == "contact") {
    // sim::ContactSettings of the feet: the default, a stiffer and a softer contact, and
    // MuJoCo's default impratio of 1 (soft friction).
    struct Contact {
      const char* label;
      std::array<double, 2> solref;
      std::array<double, 3> solimp;
      double impratio;
    };
    for (const Contact& c : {Contact{"default", {0.01, 1.0}, {0.9, 0.95, 0.001}, 10.0},
                             Contact{"stiff", {0.005, 1.0}, {0.9, 0.95, 0.001}, 10.0},
                             Contact{"soft", {0.02, 1.0}, {0.8, 0.95, 0.002}, 10.0},
                             Contact{"impratio 1", {0.01, 1.0}, {0.9, 0.95, 0.001}, 1.0}})
      p.push_back({c.label,
                   {{"solref", c.solref}, {"solimp", c.solimp}, {"impratio", c.impratio}},
                   [c](Options& o) {
                     o.contact.solref = c.solref;
                     o.contact.solimp = c.solimp;
                     o.contact.impratio = c.impratio;
                   }});
  } else if (sweep == "model-error") {
    for (unsigned seed = 1; seed <= 5; ++seed)
      p.push_back({fmt::format("seed {}", seed), {{"model_error_seed", seed}}, [seed](Options& o) {
                     o.modelErrorSeed = seed;
                   }});
  } else if (sweep == "sensing") {
    for (const bool truth : {true, false})
      p.push_back({truth ? "ground truth" : "estimated",
                   {{"ground_truth_state", truth}},
                   [truth](Options& o) { o.groundTruthState = truth; }});
  } else if (sweep == "variants") {
    for (const double s : {0.5, 2.0})
      p.push_back({fmt::format("armature x{}", s),
                   {{"armature_scale", s}, {"heavy_soles", false}},
                   [s](Options& o) { o.armatureScale = s; }});
    p.push_back({"heavy soles", {{"armature_scale", 1.0}, {"heavy_soles", true}}, [](Options& o) {
                   o.heavySoles = true;
                 }});
  } else {
    throw std::invalid_argument("robustness: no walk sweep '" + sweep + "'");
  }
  return p;
}

const std::vector<PushCase>& pushCases() {
  static const std::vector<PushCase> cases = [] {
    std::vector<PushCase> c;
    const std::vector<std::pair<std::string, Vec2>> directions{
        {"+x", Vec2(1, 0)}, {"-x", Vec2(-1, 0)}, {"+y", Vec2(0, 1)}, {"-y", Vec2(0, -1)}};
    for (const double phase : {0.25, 0.5, 0.75})
      for (const auto& [name, unit] : directions) c.push_back({name, unit, phase});
    return c;
  }();
  return cases;
}

std::size_t pointCount(const std::string& sweep) {
  return sweep == "push" ? pushCases().size() : sweepPoints(sweep).size();
}

std::vector<RobustnessRun> campaignRuns(const std::vector<std::string>& sweeps,
                                        const std::vector<std::size_t>& planCounts,
                                        const Shard& shard) {
  if (planCounts.size() != sweeps.size())
    throw std::invalid_argument("robustness: one plan count per sweep");
  std::vector<RobustnessRun> runs;
  std::size_t index = 0;
  for (std::size_t s = 0; s < sweeps.size(); ++s) {
    const std::size_t points = pointCount(sweeps[s]);
    for (std::size_t plan = 0; plan < planCounts[s]; ++plan)
      for (std::size_t point = 0; point < points; ++point, ++index)
        if (shard.holds(index)) runs.push_back({index, sweeps[s], point, plan});
  }
  return runs;
}

std::size_t pushStep(const FootstepPlan& plan, std::size_t nth) {
  if (plan.steps.empty()) throw std::invalid_argument("robustness: a plan without steps");
  const std::size_t first = std::min(std::max<std::size_t>(nth, 1) - 1, plan.steps.size() - 1);
  bool flat = true;
  for (const Footstep& f : plan.footsteps)
    flat = flat && std::abs(f.position.z() - plan.footsteps[0].position.z()) <= 0.01;
  if (flat) return first;
  for (std::size_t k = first; k < plan.steps.size(); ++k)
    if (std::abs(plan.footsteps[k + 2].position.z() - plan.footsteps[k].position.z()) > 0.01)
      return k;
  return plan.steps.size() - 1;
}

double supportMargin(const Vec2& dcm, const Vec2& soleCentre, double yaw, double halfLength,
                     double halfWidth, const Vec2& unit) {
  const Vec2 ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
  // The support function of the rectangle: its centre's projection plus the half sizes times
  // the absolute projections of its axes.
  const double farthest = unit.dot(soleCentre) + halfLength * std::abs(unit.dot(ex)) +
                          halfWidth * std::abs(unit.dot(ey));
  return farthest - unit.dot(dcm);
}

double lipmPushBound(double margin, double mass, double omega, double duration) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!(positive(mass) && positive(omega) && positive(duration) && std::isfinite(margin)))
    throw std::invalid_argument(
        "robustness: the push bound needs a finite margin and positive "
        "mass, omega and duration");
  if (margin <= 0.0) return 0.0;
  const double wt = omega * duration;
  // T e^(wT) / (e^(wT) - 1), with expm1 for short pushes.
  return mass * omega * omega * margin * duration * std::exp(wt) / std::expm1(wt);
}

ImpulseBisection bisectImpulse(double maxImpulse, double resolution,
                               const std::function<bool(double)>& survives) {
  if (!(std::isfinite(maxImpulse) && std::isfinite(resolution) && resolution > 0.0 &&
        resolution <= maxImpulse))
    throw std::invalid_argument("robustness: bisection needs 0 < resolution <= max impulse");
  ImpulseBisection b;
  const auto impulseOf = [&](long k) {
    return std::min(static_cast<double>(k) * resolution, maxImpulse);
  };
  const auto trial = [&](long k) {
    const double impulse = impulseOf(k);
    const bool ok = survives(impulse);
    b.trials.emplace_back(impulse, ok);
    return ok;
  };
  const auto top = static_cast<long>(std::floor(maxImpulse / resolution + 1e-9));
  if (trial(top)) {
    b.survived = impulseOf(top);
    b.censored = true;
    return b;
  }
  long lo = 0, hi = top;  // lo assumed survived, hi fell
  while (hi - lo > 1) {
    const long mid = (lo + hi) / 2;
    if (trial(mid))
      lo = mid;
    else
      hi = mid;
  }
  if (lo == 0 && !trial(0)) {
    b.fallsUnpushed = true;
    b.survived = 0.0;
    b.firstFall = 0.0;
    return b;
  }
  b.survived = impulseOf(lo);
  b.firstFall = impulseOf(hi);
  return b;
}

namespace {

std::string planName(const nlohmann::json& r) {
  return fmt::format("{} {}", capitalised(r.at("scenario").get<std::string>()),
                     r.at("seed").get<int>());
}

std::string setSuffix(const nlohmann::json& r) {
  return r.value("plan_set", std::string("stored")) == "fresh" ? " (fresh)" : "";
}

const char* sweepTitle(const std::string& sweep) {
  if (sweep == "friction") return "Friction (WalkLoopOptions::frictionOverride)";
  if (sweep == "contact")
    return "Contact stiffness (sim::ContactSettings solref / solimp of the feet; default "
           "(0.01, 1) / (0.9, 0.95, 0.001), stiff (0.005, 1), soft (0.02, 1) / (0.8, 0.95, 0.002); "
           "impratio 10, and the default contact with MuJoCo's impratio 1)";
  if (sweep == "model-error")
    return "Model error (WalkLoopOptions::modelErrorSeed: link masses +-10 %, CoM up to 1 cm; "
           "the controller keeps the nominal model)";
  if (sweep == "sensing")
    return "Sensing (WalkLoopOptions::groundTruthState: the simulator's state or the sensors and "
           "the estimator)";
  if (sweep == "variants")
    return "Model variants (armature x0.5, x2; heavy soles: foot links of 1 kg and 1 kg m^2, no "
           "armature; simulated robot only)";
  return "?";
}

bool walked(const nlohmann::json& r) {
  return r.value("planned", true) && !r.at("fell").get<bool>() && r.at("reached_goal").get<bool>();
}

// "median / worst" of per-walk figures with `decimals` decimals ("-" if there is none).
std::string medianAndWorst(std::vector<double> v, int decimals) {
  if (v.empty()) return "-";
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  const double median = v.size() % 2 == 1 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  return fmt::format("{:.{}f} / {:.{}f}", median, decimals, v.back(), decimals);
}

std::string walkSweepTables(const std::string& sweep, const std::vector<nlohmann::json>& rows) {
  std::string t = fmt::format(
      "### {}\n\nFigures over the walks of a point: median / worst of each walk's own figure.\n\n",
      sweepTitle(sweep));
  // Summary by point (and plan set), in run order of first appearance.
  std::vector<std::string> order;
  std::map<std::string, std::vector<const nlohmann::json*>> byPoint;
  for (const nlohmann::json& r : rows) {
    const std::string key = r.at("point").get<std::string>() + setSuffix(r);
    if (byPoint.count(key) == 0) order.push_back(key);
    byPoint[key].push_back(&r);
  }
  t += "| point | walks | at the goal, no fall | **strict successes** | falls | walks with flights "
       "| max stance slip [mm] | peak foot force / weight | friction p99 | walks with riser "
       "contact | torque / limit | speed / limit |\n"
       "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string& key : order) {
    int n = 0, ok = 0, strict = 0, falls = 0, flights = 0, risers = 0, noPlan = 0;
    std::vector<double> slip, force, p99, torque, speed;
    for (const nlohmann::json* r : byPoint[key]) {
      ++n;
      if (!r->value("planned", true)) {
        ++noPlan;
        continue;
      }
      const nlohmann::json& q = r->at("quality");
      ok += walked(*r) ? 1 : 0;
      strict += r->at("success").get<bool>() ? 1 : 0;
      falls += r->at("fell").get<bool>() ? 1 : 0;
      flights += q.at("flights").get<int>() > 0 ? 1 : 0;
      risers += q.at("riser_contact_time_s").get<double>() > 0.0 ? 1 : 0;
      slip.push_back(1e3 * q.at("max_stance_slip_m").get<double>());
      force.push_back(q.at("peak_foot_force_over_weight").get<double>());
      p99.push_back(q.at("friction_ratio_p99").get<double>());
      torque.push_back(q.at("max_torque_over_limit").get<double>());
      speed.push_back(q.at("max_speed_over_limit").get<double>());
    }
    t += fmt::format("| {} | {}{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", key, n,
                     noPlan > 0 ? fmt::format(" ({} without a plan)", noPlan) : "", ok, strict,
                     falls, flights, medianAndWorst(slip, 1), medianAndWorst(force, 2),
                     medianAndWorst(p99, 2), risers, medianAndWorst(torque, 2),
                     medianAndWorst(speed, 2));
  }
  t += "\nEvery walk:\n\n"
       "| scenario | seed | point | steps walked / planned | at the goal, no fall | **strict "
       "success** | flights | stance slip max [mm] | peak foot force / weight | friction p99 | "
       "riser contact [s] | torque / limit | speed / limit (joint) |\n"
       "|---|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (const nlohmann::json& r : rows) {
    const std::string point = r.at("point").get<std::string>() + setSuffix(r);
    if (!r.value("planned", true)) {
      t += fmt::format("| {} | {} | {} | no plan | - | no | - | - | - | - | - | - | - |\n",
                       capitalised(r.at("scenario").get<std::string>()), r.at("seed").get<int>(),
                       point);
      continue;
    }
    const nlohmann::json& q = r.at("quality");
    t += fmt::format(
        "| {} | {} | {} | {} / {} | {} | {} | {} | {:.1f} | {:.2f} | {:.2f} | {:.3f} | {:.2f} | "
        "{:.2f} ({}) |\n",
        capitalised(r.at("scenario").get<std::string>()), r.at("seed").get<int>(), point,
        r.at("steps_taken").get<int>(), r.at("steps_planned").get<int>(), goalCell(r),
        r.at("success").get<bool>() ? "**yes**" : "no", q.at("flights").get<int>(),
        1e3 * q.at("max_stance_slip_m").get<double>(),
        q.at("peak_foot_force_over_weight").get<double>(), q.at("friction_ratio_p99").get<double>(),
        q.at("riser_contact_time_s").get<double>(), q.at("max_torque_over_limit").get<double>(),
        q.at("max_speed_over_limit").get<double>(), q.at("max_speed_joint").get<std::string>());
  }
  return t + "\n";
}

std::string impulseCell(const nlohmann::json& r) {
  if (r.at("falls_unpushed").get<bool>()) return "falls unpushed";
  const double s = r.at("survived_impulse_ns").get<double>();
  return r.at("censored").get<bool>() ? fmt::format(">= {:.1f}", s) : fmt::format("{:.1f}", s);
}

// The LIPM bound of a push record and the survived impulse's share of it.
std::string boundCell(const nlohmann::json& r) {
  if (!r.contains("lipm_bound") || !r.at("lipm_bound").is_object()) return "-";
  const double bound = r.at("lipm_bound").at("impulse_ns").get<double>();
  // A share of a bound below 1 N s says nothing (the DCM is at the edge already).
  if (!(bound >= 1.0)) return fmt::format("{:.1f}", bound);
  return fmt::format("{:.1f} ({:.0f} %)", bound,
                     100.0 * r.at("survived_impulse_ns").get<double>() / bound);
}

std::string pushTables(const std::vector<nlohmann::json>& rows) {
  std::string t =
      "### Pushes: the largest impulse survived [N s]\n\n"
      "A 0.1 s constant force on the waist's centre of mass, beginning 25 / 50 / 75 % into the "
      "single support of the pushed step, in the frame of its support sole (+x forward, +y to the "
      "left); survived = no fall until 3 s after the push ends (or the walk's end); bisection on "
      "the grid of 0.5 N s in [0, 40] N s.\n\n"
      "| plan | terrain | pushed step | direction | 25 % | 50 % | 75 % |\n"
      "|---|---|---:|---|---:|---:|---:|\n";
  // plan -> direction -> phase -> record
  std::vector<std::string> plans;
  std::map<std::string, std::map<std::string, std::map<double, const nlohmann::json*>>> grid;
  for (const nlohmann::json& r : rows) {
    const std::string plan = planName(r);
    if (grid.count(plan) == 0) plans.push_back(plan);
    const nlohmann::json& p = r.at("parameters");
    grid[plan][p.at("direction").get<std::string>()][p.at("phase").get<double>()] = &r;
  }
  // One row per plan and direction: `head` (the row's first cells, from any of its records'
  // parameters), then `cell` of each phase's record.
  const auto gridRows =
      [&](const std::function<std::string(const std::string& plan, const nlohmann::json& parameters,
                                          const char* direction)>& head,
          const std::function<std::string(const nlohmann::json&)>& cell) {
        for (const std::string& plan : plans) {
          for (const char* dir : {"+x", "-x", "+y", "-y"}) {
            const auto d = grid[plan].find(dir);
            if (d == grid[plan].end()) continue;
            t += head(plan, d->second.begin()->second->at("parameters"), dir);
            for (const double phase : {0.25, 0.5, 0.75}) {
              const auto c = d->second.find(phase);
              t += fmt::format(" {} |",
                               c == d->second.end() ? std::string("not run") : cell(*c->second));
            }
            t += "\n";
          }
        }
      };
  gridRows(
      [](const std::string& plan, const nlohmann::json& p, const char* dir) {
        return fmt::format("| {} | {} | {} | {} |", plan, p.at("terrain").get<std::string>(),
                           p.at("push_step").get<int>(), dir);
      },
      impulseCell);
  t += "\nThe linear inverted pendulum's bound on the same pushes without a step [N s] "
       "(lipmPushBound: the largest impulse after which the DCM of the unpushed walk at the push's "
       "start, pushed, ends the push no farther than the support sole's farthest point in the "
       "push's direction, the ZMP held there; no angular momentum about the CoM, constant CoM "
       "height); in brackets, the survived impulse as a share of it. A step that widens the "
       "support in that direction, or a change of angular "
       "momentum, is the only way past it. Towards the support foot's outer side (-y for a right "
       "support foot, +y for a left one) no step of the other foot widens the support unless it "
       "crosses over:\n\n"
       "| plan | support foot | direction | 25 % | 50 % | 75 % |\n"
       "|---|---|---|---:|---:|---:|\n";
  gridRows(
      [](const std::string& plan, const nlohmann::json& p, const char* dir) {
        return fmt::format("| {} | {} | {} |", plan, p.value("support_foot", std::string("-")),
                           dir);
      },
      boundCell);
  t += "\nEvery bisection (the walk figures are those of the walk at the survived impulse, which "
       "stops 3 s after the push):\n\n"
       "| plan | direction | phase | push start [s] | survived [N s] | first fall [N s] (reason) | "
       "walks | flights | stance slip max [mm] | peak foot force / weight | friction p99 | speed / "
       "limit |\n"
       "|---|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|\n";
  for (const nlohmann::json& r : rows) {
    const nlohmann::json& p = r.at("parameters");
    const nlohmann::json& q = r.at("quality");
    const double fall = r.at("first_fall_impulse_ns").get<double>();
    t += fmt::format(
        "| {} | {} | {:.0f} % | {:.2f} | {} | {} | {} | {} | {:.1f} | {:.2f} | {:.2f} | {:.2f} |\n",
        planName(r), p.at("direction").get<std::string>(), 100.0 * p.at("phase").get<double>(),
        p.at("push_start_s").get<double>(), impulseCell(r),
        fall < 0.0 ? std::string("-")
                   : fmt::format("{:.1f} ({})", fall, r.at("first_fall_reason").get<std::string>()),
        r.at("trials").size(), q.at("flights").get<int>(),
        1e3 * q.at("max_stance_slip_m").get<double>(),
        q.at("peak_foot_force_over_weight").get<double>(), q.at("friction_ratio_p99").get<double>(),
        q.at("max_speed_over_limit").get<double>());
  }
  return t + "\n";
}

std::vector<nlohmann::json> sortedRecords(std::vector<nlohmann::json> records) {
  std::vector<nlohmann::json> out;
  for (nlohmann::json& r : records)
    if (r.is_object() && r.contains("sweep") && r.contains("run_index"))
      out.push_back(std::move(r));
  std::stable_sort(out.begin(), out.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a.at("run_index").get<std::size_t>() < b.at("run_index").get<std::size_t>();
  });
  return out;
}

}  // namespace

std::string robustnessTables(std::vector<nlohmann::json> records) {
  const std::vector<nlohmann::json> rows = sortedRecords(std::move(records));
  std::string t;
  for (const std::string& sweep : robustnessSweeps()) {
    std::vector<nlohmann::json> of;
    for (const nlohmann::json& r : rows)
      if (r.at("sweep").get<std::string>() == sweep) of.push_back(r);
    if (of.empty()) continue;
    t += sweep == "push" ? pushTables(of) : walkSweepTables(sweep, of);
  }
  if (t.empty()) t = "No robustness record.\n";
  return t;
}

bool drawImpulsePlot(const std::vector<nlohmann::json>& records, const std::string& path) {
  const std::vector<nlohmann::json> rows = sortedRecords(records);
  std::vector<std::string> plans;
  std::map<std::string, std::map<std::string, std::map<double, double>>> grid;
  std::map<std::string, std::string> subtitle;
  // plan -> the support foot's outer side ("-y" for a right foot, "+y" for a left one) -> phase
  // -> the LIPM bound there: the pushes no step of the other foot helps with.
  std::map<std::string, std::pair<std::string, std::map<double, double>>> outerBound;
  for (const nlohmann::json& r : rows) {
    if (r.at("sweep").get<std::string>() != "push") continue;
    const std::string plan = planName(r);
    if (grid.count(plan) == 0) plans.push_back(plan);
    const nlohmann::json& p = r.at("parameters");
    const std::string direction = p.at("direction").get<std::string>();
    grid[plan][direction][100.0 * p.at("phase").get<double>()] =
        r.at("survived_impulse_ns").get<double>();
    const std::string foot = p.value("support_foot", std::string());
    const std::string outer = foot == "R" ? "-y" : foot == "L" ? "+y" : "";
    if (!outer.empty() && direction == outer && r.contains("lipm_bound") &&
        r.at("lipm_bound").is_object()) {
      outerBound[plan].first = outer;
      outerBound[plan].second[100.0 * p.at("phase").get<double>()] =
          r.at("lipm_bound").at("impulse_ns").get<double>();
    }
    subtitle[plan] = fmt::format("{} ({}), step {}{}", plan, p.at("terrain").get<std::string>(),
                                 p.at("push_step").get<int>(),
                                 p.contains("support_foot")
                                     ? ", support foot " + p.at("support_foot").get<std::string>()
                                     : std::string());
  }
  if (plans.empty()) return false;
  double top = 25.0;  // [N s]
  for (const auto& [name, byDirection] : grid)
    for (const auto& [direction, byPhase] : byDirection)
      for (const auto& [phase, impulse] : byPhase) top = std::max(top, impulse + 2.0);
  viz::ChartOptions options;
  options.timeLabel = "push start, share of the single support [%]";
  options.panelHeight = 220;
  viz::TimeSeriesChart chart(options);
  chart.setTitle("Largest push impulse survived");
  chart.setSubtitle(
      "0.1 s push on the waist, in the support sole's frame; bisection to 0.5 N s in [0, 40] N s");
  chart.setTimeRange(20.0, 80.0);
  chart.setCaption(
      "Survived: no fall until 3 s after the push ends. 40 N s is the top of the range (a "
      "survived 40 is a lower bound). Dotted: issue 13's target, 15 N s in every direction and "
      "phase. Thin: the linear inverted pendulum's bound without a step towards the support "
      "foot's outer side, where no step of the other foot widens the support.");
  const std::vector<std::vector<double>> dashes{{}, {6.0, 4.0}, {2.0, 3.0}, {8.0, 3.0, 2.0, 3.0}};
  const std::vector<std::string> names{" (forward)", " (backward)", " (left)", " (right)"};
  for (const std::string& plan : plans) {
    viz::Panel& panel = chart.addPanel("impulse [N s]");
    panel.setTitle(subtitle[plan]);
    panel.setYRange(0.0, top);
    std::size_t i = 0;
    for (const char* dir : {"+x", "-x", "+y", "-y"}) {
      const auto d = grid[plan].find(dir);
      if (d != grid[plan].end()) {
        std::vector<double> x, y;
        for (const auto& [phase, impulse] : d->second) {
          x.push_back(phase);
          y.push_back(impulse);
        }
        viz::LineStyle style;
        style.colour = viz::categorical(i);
        style.width = 2.2;
        style.dash = dashes[i];
        panel.addSeries(std::string("push ") + dir + names[i], x, y, style);
      }
      ++i;
    }
    const auto b = outerBound.find(plan);
    if (b != outerBound.end()) {
      std::vector<double> x, y;
      for (const auto& [phase, impulse] : b->second.second) {
        x.push_back(phase);
        y.push_back(impulse);
      }
      const std::size_t k = b->second.first == "+y" ? 2 : 3;
      viz::LineStyle style = viz::LineStyle::dashed(viz::categorical(k), 1.0, 1.5, 2.5);
      panel.addSeries("LIPM bound " + b->second.first, x, y, style);
    }
    panel.addLevel(15.0, "target 15 N s",
                   viz::LineStyle::dashed(viz::palette::kInk, 1.0, 2.0, 3.0));
  }
  chart.save(path);
  return true;
}

}  // namespace wos::cli
