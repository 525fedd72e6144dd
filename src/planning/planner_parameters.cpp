#include "wos/planning/planner_parameters.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "wos/core/error.hpp"
#include "wos/core/yaml_reader.hpp"

namespace wos::planning {
namespace {

#define WOS_KEY(member) [](PlannerParameters& p) -> double& { return p.member; }

// Every scalar key: its group, YAML name, member, the largest value that still means something
// (in the key's unit; beyond it a value is a typo, or it overflows the grids built from it: a
// margin of 1e12 m turned R1 off), the paper's value and the meaning (docs/planner.md's table is
// parameterTableMarkdown() of this).
const std::vector<ParameterKey>& table() {
  static const std::vector<ParameterKey> k = {
      {"rrt", "k_mu", WOS_KEY(rrt.kMu), 1e6, "1", "angular weight of mu [m/rad]"},
      {"rrt", "k_gamma", WOS_KEY(rrt.kGamma), 1e6, "0", "angular weight of gamma (Eq. 4) [m/rad]"},
      {"rrt", "r_neigh", WOS_KEY(rrt.rNeigh), 10, "-",
       "neighbour radius [m]: encloses the whole R2-admissible region (sqrt(0.24^2 + 0.32^2 + "
       "0.16^2) = 0.431 m), so no larger value changes the result"},
      {"rrt", "goal_bias", WOS_KEY(rrt.goalBias), 1, "- (0)",
       "probability of sampling p_rand in G"},
      {"rrt", "primitive_greedy", WOS_KEY(rrt.primitiveGreedy), 1, "- (0)",
       "probability of taking the primitive closest to p_rand under mu (recommended: 0.5)"},
      {"rrt", "primitive_attempts", WOS_KEY(rrt.primitiveAttempts), 1000, "- (1)",
       "primitives tried per iteration until one passes R1-R3 (recommended: 3)"},
      {"rrt", "path_bias", WOS_KEY(rrt.pathBias), 1, "- (0)",
       "probability, once a plan exists, of drawing p_rand about the best plan (recommended: "
       "0.6, see docs/benchmarks.md)"},
      {"rrt", "path_bias_sigma", WOS_KEY(rrt.pathBiasSigma), 100, "-",
       "standard deviation per axis of `path_bias`'s offsets [m] (recommended: 0.2)"},
      {"rrt", "rewire_keeps_subtrees", WOS_KEY(rrt.rewireKeepsSubtrees), 1, "- (0)",
       "1: a rewire whose relocated swing foot would break one of the vertex's children's steps "
       "is not made (0, the paper's footnote 8: the child's subtree is removed); recommended 1 "
       "with `path_bias`"},
      {"rrt", "sample_reachable", WOS_KEY(rrt.sampleReachable), 1, "- (0)",
       "1: p_rand uniform over the foot-centre cells reachable from the start "
       "(`ReachableRegion`, off-line maps) instead of the whole map (recommended: 1)"},
      {"swing", "h_min", WOS_KEY(swing.hMin), 1, "0.02",
       "first apex height tried (Procedure 2) [m]"},
      {"swing", "h_max", WOS_KEY(swing.hMax), 1, "0.24",
       "last apex height tried (Procedure 2) [m]"},
      {"swing", "dh", WOS_KEY(swing.dh), 1, "0.02", "apex height increment (Procedure 2) [m]"},
      {"swing", "swing_sample_spacing", WOS_KEY(swing.sampleSpacing), 1, "-",
       "max travel of any sole point per swing interval [cells]"},
      {"kinematics", "dx_minus", WOS_KEY(kinematics.dxMinus), 5, "0.08", "Eq. (1) [m]"},
      {"kinematics", "dx_plus", WOS_KEY(kinematics.dxPlus), 5, "0.24", "Eq. (1) [m]"},
      {"kinematics", "dy_minus", WOS_KEY(kinematics.dyMinus), 5, "0.07", "Eq. (1) [m]"},
      {"kinematics", "dy_plus", WOS_KEY(kinematics.dyPlus), 5, "0.07", "Eq. (1) [m]"},
      {"kinematics", "dz_minus", WOS_KEY(kinematics.dzMinus), 5, "0.16", "Eq. (2) [m]"},
      {"kinematics", "dz_plus", WOS_KEY(kinematics.dzPlus), 5, "0.16", "Eq. (2) [m]"},
      {"kinematics", "dtheta_minus", WOS_KEY(kinematics.dthetaMinus), 3.15, "**0.3**",
       "Eq. (3) [rad]; see below"},
      {"kinematics", "dtheta_plus", WOS_KEY(kinematics.dthetaPlus), 3.15, "**0.3**",
       "Eq. (3) [rad]; see below"},
      {"kinematics", "ell", WOS_KEY(kinematics.ell), 5, "0.25",
       "nominal lateral distance between the feet, Eq. (1) [m]"},
      {"body", "z_b", WOS_KEY(body.zB), 10, "0.3",
       "height of B's base above the stance midpoint [m]"},
      {"body", "h_b", WOS_KEY(body.hB), 10, "1.2", "height of the body cylinder B [m]"},
      {"body", "r_b", WOS_KEY(body.rB), 5, "0.25", "radius of the body cylinder B [m]"},
      {"body", "r_s", WOS_KEY(body.rS), 5, "-",
       "support body disc about each landing (0: off) [m]; `wos walk` plans with r_s = 0.25 "
       "(`--support-body-radius`), see \"Feasibility\""},
      {"body", "z_s", WOS_KEY(body.zS), 10, "-",
       "height of the support body disc's base above the landing [m]"},
      {"footholds", "footprint_margin", WOS_KEY(footprintMargin), 0.5, "-",
       "sole enlargement per side for R1 and R3 [m]; `wos walk` plans with 0.01 (the paper's "
       "\"enlarged footprint\", see below)"},
      {"footholds", "height_tolerance", WOS_KEY(heightTolerance), 1, "-", "\"same height\" [m]"},
      {"footholds", "foothold_adjust", WOS_KEY(adjustment.enabled), 1, "- (0)",
       "1: a footstep failing R1 with most of its sole on one level is moved (within R2, "
       "`foothold_max_shift`, `foothold_max_rotation`) to the pose of largest margin on it "
       "(recommended and on-line walk: 1)"},
      {"footholds", "foothold_max_shift", WOS_KEY(adjustment.maxShift), 0.5, "-",
       "largest displacement per axis of an adjusted footstep [m]"},
      {"footholds", "foothold_max_rotation", WOS_KEY(adjustment.maxRotation), 1, "-",
       "largest rotation of an adjusted footstep [rad]"},
      {"footholds", "foothold_target_margin", WOS_KEY(adjustment.targetMargin), 0.2, "-",
       "margin to the level's edges an adjusted footstep seeks beyond R1 [m]"},
      {"cost", "weight_steps", WOS_KEY(weights.steps), 1e6, "-",
       "weight of l_1 (set by `--criterion`)"},
      {"cost", "weight_height", WOS_KEY(weights.height), 1e6, "-",
       "weight of l_2 (set by `--criterion`) [1/m]"},
      {"cost", "weight_clearance", WOS_KEY(weights.clearance), 1e6, "-",
       "weight of l_3 (set by `--criterion`) [m]"},
      {"cost", "min_clearance", WOS_KEY(minClearance), 10, "-", "sigma floor in l_3 [m]"},
      {"cost", "weight_margin", WOS_KEY(weights.margin), 1e6, "- (0)",
       "weight of l_4 = 1 / max(foothold margin, `min_margin`), the landing's margin to its "
       "level's edges (see \"Foothold adjustment\") [m]"},
      {"cost", "min_margin", WOS_KEY(minMargin), 1, "-", "foothold margin floor in l_4 [m]"},
      {"cost", "max_margin", WOS_KEY(maxMargin), 1, "-",
       "the foothold margin is measured up to this, in whole cells [m]"},
      {"timing", "t_ss", WOS_KEY(singleSupportDuration), 10, "Sec. 3.3",
       "single support duration written into the plan [s]"},
      {"timing", "t_ds", WOS_KEY(doubleSupportDuration), 10, "Sec. 3.3",
       "double support duration written into the plan [s]"},
      {"astar", "astar_weight", WOS_KEY(astar.weight), 1e6, "5", "w of the heuristic"},
      {"astar", "astar_position_bin", WOS_KEY(astar.positionBin), 10, "-",
       "A* duplicate detection: position bin [m]; 0: exact (1e-6 m)"},
      {"astar", "astar_yaw_bin", WOS_KEY(astar.yawBin), 3.15, "-",
       "A* duplicate detection: yaw bin [rad]; 0: exact (1e-6 rad)"},
      {"astar", "astar_max_nodes", WOS_KEY(astar.maxNodes), 1e9, "-", "A* node cap"},
      {"astar", "astar_heuristic", WOS_KEY(astar.heuristic), 1, "-",
       "A* heuristic: 0 distance / longest primitive, 1 the step lower bound (admissible, "
       "consistent; see \"A lower bound on the steps\")"},
  };
  return k;
}

#undef WOS_KEY

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

std::string toString(Criterion c) {
  switch (c) {
    case Criterion::Steps:
      return "steps";
    case Criterion::Height:
      return "height";
    case Criterion::Clearance:
      return "clearance";
  }
  return "steps";
}

Criterion parseCriterion(const std::string& s) {
  if (s == "steps") return Criterion::Steps;
  if (s == "height") return Criterion::Height;
  if (s == "clearance") return Criterion::Clearance;
  throw InputError("", "criterion", "must be steps, height or clearance", s);
}

EdgeCostWeights EdgeCostWeights::of(Criterion c) {
  switch (c) {
    case Criterion::Steps:
      return {1.0, 0.0, 0.0};
    case Criterion::Height:
      return {0.0, 1.0, 0.0};
    case Criterion::Clearance:
      return {0.0, 0.0, 1.0};
  }
  return {};
}

void PlannerParameters::validate(const std::string& source) const {
  const auto need = [&](bool ok, const char* key, const char* problem, double v) {
    if (!ok) throw InputError(source, key, problem, num(v));
  };
  const auto positive = [&](double v, const char* key) { need(v > 0, key, "must be > 0", v); };
  const auto nonNegative = [&](double v, const char* key) { need(v >= 0, key, "must be >= 0", v); };
  for (const auto& [name, value] : scalars())
    if (!std::isfinite(value)) throw InputError(source, name, "must be finite", num(value));
  {
    PlannerParameters copy = *this;
    for (const ParameterKey& k : table())
      if (k.ref(copy) > k.max)
        throw InputError(source, k.name, "must be at most " + num(k.max), num(k.ref(copy)));
  }
  positive(rrt.kMu, "k_mu");
  nonNegative(rrt.kGamma, "k_gamma");
  positive(rrt.rNeigh, "r_neigh");
  need(rrt.goalBias >= 0 && rrt.goalBias <= 1, "goal_bias", "must lie in [0, 1]", rrt.goalBias);
  need(rrt.primitiveGreedy >= 0 && rrt.primitiveGreedy <= 1, "primitive_greedy",
       "must lie in [0, 1]", rrt.primitiveGreedy);
  need(rrt.primitiveAttempts >= 1 && rrt.primitiveAttempts <= 1000 &&
           rrt.primitiveAttempts == std::floor(rrt.primitiveAttempts),
       "primitive_attempts", "must be an integer in [1, 1000]", rrt.primitiveAttempts);
  need(rrt.pathBias >= 0 && rrt.pathBias <= 1, "path_bias", "must lie in [0, 1]", rrt.pathBias);
  positive(rrt.pathBiasSigma, "path_bias_sigma");
  need(rrt.rewireKeepsSubtrees == 0 || rrt.rewireKeepsSubtrees == 1, "rewire_keeps_subtrees",
       "must be 0 or 1", rrt.rewireKeepsSubtrees);
  need(rrt.sampleReachable == 0 || rrt.sampleReachable == 1, "sample_reachable", "must be 0 or 1",
       rrt.sampleReachable);
  nonNegative(swing.hMin, "h_min");
  need(swing.hMax >= swing.hMin, "h_max", "must be >= h_min", swing.hMax);
  positive(swing.dh, "dh");
  need(swing.sampleSpacing > 0 && swing.sampleSpacing <= 1, "swing_sample_spacing",
       "must lie in (0, 1] cells", swing.sampleSpacing);
  for (auto [v, k] : {std::pair{kinematics.dxMinus, "dx_minus"},
                      {kinematics.dxPlus, "dx_plus"},
                      {kinematics.dyMinus, "dy_minus"},
                      {kinematics.dyPlus, "dy_plus"},
                      {kinematics.dzMinus, "dz_minus"},
                      {kinematics.dzPlus, "dz_plus"},
                      {kinematics.dthetaMinus, "dtheta_minus"},
                      {kinematics.dthetaPlus, "dtheta_plus"}})
    nonNegative(v, k);
  nonNegative(kinematics.ell, "ell");
  nonNegative(body.zB, "z_b");
  positive(body.hB, "h_b");
  positive(body.rB, "r_b");
  nonNegative(body.rS, "r_s");
  nonNegative(body.zS, "z_s");
  nonNegative(footprintMargin, "footprint_margin");
  need(adjustment.enabled == 0 || adjustment.enabled == 1, "foothold_adjust", "must be 0 or 1",
       adjustment.enabled);
  nonNegative(adjustment.maxShift, "foothold_max_shift");
  nonNegative(adjustment.maxRotation, "foothold_max_rotation");
  nonNegative(adjustment.targetMargin, "foothold_target_margin");
  positive(heightTolerance, "height_tolerance");
  nonNegative(weights.steps, "weight_steps");
  nonNegative(weights.height, "weight_height");
  nonNegative(weights.clearance, "weight_clearance");
  nonNegative(weights.margin, "weight_margin");
  positive(minMargin, "min_margin");
  nonNegative(maxMargin, "max_margin");
  need(weights.steps + weights.height + weights.clearance + weights.margin > 0, "weight_steps",
       "at least one cost weight must be > 0", weights.steps);
  positive(minClearance, "min_clearance");
  positive(singleSupportDuration, "t_ss");
  nonNegative(doubleSupportDuration, "t_ds");
  need(astar.weight >= 1, "astar_weight", "must be >= 1", astar.weight);
  nonNegative(astar.positionBin, "astar_position_bin");
  nonNegative(astar.yawBin, "astar_yaw_bin");
  need(astar.heuristic == 0 || astar.heuristic == 1, "astar_heuristic", "must be 0 or 1",
       astar.heuristic);
  need(astar.maxNodes >= 1, "astar_max_nodes", "must be >= 1", astar.maxNodes);
  if (catalogue.forSupport(Foot::Right).empty())
    throw InputError(source, "catalogue", "must hold at least one primitive");
}

void PlannerParameters::set(const std::string& key, const std::string& value,
                            const std::string& source) {
  for (const ParameterKey& k : table()) {
    if (key != k.name) continue;
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      throw InputError(source, key, "not a number", value);
    }
    if (used != value.size()) throw InputError(source, key, "not a number", value);
    if (!std::isfinite(v)) throw InputError(source, key, "must be finite", value);
    k.ref(*this) = v;
    return;
  }
  throw InputError(source, key, "unknown planner parameter (see docs/planner.md)");
}

std::vector<std::pair<std::string, double>> PlannerParameters::scalars() const {
  std::vector<std::pair<std::string, double>> out;
  PlannerParameters copy = *this;
  for (const ParameterKey& k : table()) out.emplace_back(k.name, k.ref(copy));
  return out;
}

const std::vector<ParameterKey>& parameterKeys() {
  return table();
}

std::string parameterTableMarkdown() {
  PlannerParameters defaults;
  std::string out = "| Group | Key | Default | Paper | Meaning |\n|---|---|---|---|---|\n";
  for (const ParameterKey& k : table())
    out += fmt::format("| {} | `{}` | {} | {} | {} |\n", k.group, k.name, k.ref(defaults), k.paper,
                       k.meaning);
  out +=
      "| catalogue | `catalogue: {forward, lateral, yaw}` | paper's U | Sec. 3.2.4 | "
      "right-support values; left support mirrored |\n";
  return out;
}

PlannerParameters parsePlannerParameters(const std::string& yamlText, const std::string& source,
                                         PlannerParameters base) {
  const YAML::Node root = parseYaml(yamlText, source);
  YamlMap m(root, source, "");
  for (const ParameterKey& k : table())
    if (m.has(k.name)) k.ref(base) = m.number(k.name);
  if (m.has("catalogue")) {
    YamlMap c = m.map("catalogue");
    base.catalogue =
        PrimitiveCatalogue(c.numberList("forward"), c.numberList("lateral"), c.numberList("yaw"));
    c.finish();
  }
  m.finish();
  base.validate(source);
  return base;
}

PlannerParameters loadPlannerParameters(const std::string& path, PlannerParameters base) {
  return parsePlannerParameters(readTextFile(path), path, std::move(base));
}

std::string nonDefaultParameters(const PlannerParameters& p) {
  PlannerParameters ref;
  ref.weights = p.weights;
  const auto mine = p.scalars(), paper = ref.scalars();
  std::string out;
  for (std::size_t i = 0; i < mine.size(); ++i)
    if (mine[i].second != paper[i].second)
      out += (out.empty() ? "" : ", ") + mine[i].first + "=" + fmt::format("{}", mine[i].second);
  if (p.catalogue.forwardValues() != ref.catalogue.forwardValues() ||
      p.catalogue.lateralValues() != ref.catalogue.lateralValues() ||
      p.catalogue.yawValues() != ref.catalogue.yawValues())
    out += std::string(out.empty() ? "" : ", ") + "catalogue=custom";
  return out;
}

PlannerParameters scaledForRobot(const PlannerParameters& p, double lengthScale) {
  if (!(lengthScale > 0.0) || !std::isfinite(lengthScale))
    throw std::invalid_argument("planner parameters: the length scale must be positive");
  if (lengthScale == 1.0) return p;
  PlannerParameters q = p;
  const double l = lengthScale, t = std::sqrt(lengthScale);
  for (double* x :
       {&q.kinematics.dxMinus, &q.kinematics.dxPlus, &q.kinematics.dyMinus, &q.kinematics.dyPlus,
        &q.kinematics.dzMinus, &q.kinematics.dzPlus, &q.kinematics.ell, &q.swing.hMin,
        &q.swing.hMax, &q.swing.dh, &q.body.zB, &q.body.hB, &q.body.rB, &q.body.rS, &q.body.zS,
        &q.rrt.rNeigh, &q.rrt.pathBiasSigma, &q.astar.positionBin, &q.adjustment.maxShift})
    *x *= l;
  q.singleSupportDuration *= t;
  q.doubleSupportDuration *= t;
  std::vector<double> forward = p.catalogue.forwardValues(), lateral = p.catalogue.lateralValues();
  for (double& x : forward) x *= l;
  for (double& x : lateral) x *= l;
  q.catalogue = PrimitiveCatalogue(forward, lateral, p.catalogue.yawValues());
  return q;
}

}  // namespace wos::planning
