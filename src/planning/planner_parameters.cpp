#include "wos/planning/planner_parameters.hpp"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "wos/core/error.hpp"
#include "wos/core/yaml_reader.hpp"

namespace wos::planning {
namespace {

// The table of scalar keys: name, member accessor, and the largest value that still means
// something (in the key's unit: m, s, rad, or none; docs/planner.md). Beyond it a value is a
// typo, or it overflows the grids built from it (a margin of 1e12 m turned R1 off).
struct Key {
  const char* name;
  std::function<double&(PlannerParameters&)> ref;
  double max;
};

const std::vector<Key>& keys() {
  static const std::vector<Key> k = {
      {"k_mu", [](PlannerParameters& p) -> double& { return p.kMu; }, 1e6},
      {"k_gamma", [](PlannerParameters& p) -> double& { return p.kGamma; }, 1e6},
      {"r_neigh", [](PlannerParameters& p) -> double& { return p.rNeigh; }, 10},
      {"goal_bias", [](PlannerParameters& p) -> double& { return p.goalBias; }, 1},
      {"primitive_greedy", [](PlannerParameters& p) -> double& { return p.primitiveGreedy; }, 1},
      {"primitive_attempts", [](PlannerParameters& p) -> double& { return p.primitiveAttempts; },
       1000},
      {"path_bias", [](PlannerParameters& p) -> double& { return p.pathBias; }, 1},
      {"path_bias_sigma", [](PlannerParameters& p) -> double& { return p.pathBiasSigma; }, 100},
      {"rewire_keeps_subtrees",
       [](PlannerParameters& p) -> double& { return p.rewireKeepsSubtrees; }, 1},
      {"sample_reachable", [](PlannerParameters& p) -> double& { return p.sampleReachable; }, 1},
      {"h_min", [](PlannerParameters& p) -> double& { return p.hMin; }, 1},
      {"h_max", [](PlannerParameters& p) -> double& { return p.hMax; }, 1},
      {"dh", [](PlannerParameters& p) -> double& { return p.dh; }, 1},
      {"swing_sample_spacing", [](PlannerParameters& p) -> double& { return p.swingSampleSpacing; },
       1},
      {"dx_minus", [](PlannerParameters& p) -> double& { return p.dxMinus; }, 5},
      {"dx_plus", [](PlannerParameters& p) -> double& { return p.dxPlus; }, 5},
      {"dy_minus", [](PlannerParameters& p) -> double& { return p.dyMinus; }, 5},
      {"dy_plus", [](PlannerParameters& p) -> double& { return p.dyPlus; }, 5},
      {"dz_minus", [](PlannerParameters& p) -> double& { return p.dzMinus; }, 5},
      {"dz_plus", [](PlannerParameters& p) -> double& { return p.dzPlus; }, 5},
      {"dtheta_minus", [](PlannerParameters& p) -> double& { return p.dthetaMinus; }, 3.15},
      {"dtheta_plus", [](PlannerParameters& p) -> double& { return p.dthetaPlus; }, 3.15},
      {"ell", [](PlannerParameters& p) -> double& { return p.ell; }, 5},
      {"z_b", [](PlannerParameters& p) -> double& { return p.zB; }, 10},
      {"h_b", [](PlannerParameters& p) -> double& { return p.hB; }, 10},
      {"r_b", [](PlannerParameters& p) -> double& { return p.rB; }, 5},
      {"r_s", [](PlannerParameters& p) -> double& { return p.rS; }, 5},
      {"z_s", [](PlannerParameters& p) -> double& { return p.zS; }, 10},
      {"footprint_margin", [](PlannerParameters& p) -> double& { return p.footprintMargin; }, 0.5},
      {"height_tolerance", [](PlannerParameters& p) -> double& { return p.heightTolerance; }, 1},
      {"weight_steps", [](PlannerParameters& p) -> double& { return p.weights.steps; }, 1e6},
      {"weight_height", [](PlannerParameters& p) -> double& { return p.weights.height; }, 1e6},
      {"weight_clearance", [](PlannerParameters& p) -> double& { return p.weights.clearance; },
       1e6},
      {"min_clearance", [](PlannerParameters& p) -> double& { return p.minClearance; }, 10},
      {"t_ss", [](PlannerParameters& p) -> double& { return p.singleSupportDuration; }, 10},
      {"t_ds", [](PlannerParameters& p) -> double& { return p.doubleSupportDuration; }, 10},
      {"astar_weight", [](PlannerParameters& p) -> double& { return p.astarWeight; }, 1e6},
      {"astar_position_bin", [](PlannerParameters& p) -> double& { return p.astarPositionBin; },
       10},
      {"astar_yaw_bin", [](PlannerParameters& p) -> double& { return p.astarYawBin; }, 3.15},
      {"astar_max_nodes", [](PlannerParameters& p) -> double& { return p.astarMaxNodes; }, 1e9},
  };
  return k;
}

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
    for (const Key& k : keys())
      if (k.ref(copy) > k.max)
        throw InputError(source, k.name, "must be at most " + num(k.max), num(k.ref(copy)));
  }
  positive(kMu, "k_mu");
  nonNegative(kGamma, "k_gamma");
  positive(rNeigh, "r_neigh");
  need(goalBias >= 0 && goalBias <= 1, "goal_bias", "must lie in [0, 1]", goalBias);
  need(primitiveGreedy >= 0 && primitiveGreedy <= 1, "primitive_greedy", "must lie in [0, 1]",
       primitiveGreedy);
  need(primitiveAttempts >= 1 && primitiveAttempts <= 1000 &&
           primitiveAttempts == std::floor(primitiveAttempts),
       "primitive_attempts", "must be an integer in [1, 1000]", primitiveAttempts);
  need(pathBias >= 0 && pathBias <= 1, "path_bias", "must lie in [0, 1]", pathBias);
  positive(pathBiasSigma, "path_bias_sigma");
  need(rewireKeepsSubtrees == 0 || rewireKeepsSubtrees == 1, "rewire_keeps_subtrees",
       "must be 0 or 1", rewireKeepsSubtrees);
  need(sampleReachable == 0 || sampleReachable == 1, "sample_reachable", "must be 0 or 1",
       sampleReachable);
  nonNegative(hMin, "h_min");
  need(hMax >= hMin, "h_max", "must be >= h_min", hMax);
  positive(dh, "dh");
  need(swingSampleSpacing > 0 && swingSampleSpacing <= 1, "swing_sample_spacing",
       "must lie in (0, 1] cells", swingSampleSpacing);
  for (auto [v, k] : {std::pair{dxMinus, "dx_minus"},
                      {dxPlus, "dx_plus"},
                      {dyMinus, "dy_minus"},
                      {dyPlus, "dy_plus"},
                      {dzMinus, "dz_minus"},
                      {dzPlus, "dz_plus"},
                      {dthetaMinus, "dtheta_minus"},
                      {dthetaPlus, "dtheta_plus"}})
    nonNegative(v, k);
  nonNegative(ell, "ell");
  nonNegative(zB, "z_b");
  positive(hB, "h_b");
  positive(rB, "r_b");
  nonNegative(rS, "r_s");
  nonNegative(zS, "z_s");
  nonNegative(footprintMargin, "footprint_margin");
  positive(heightTolerance, "height_tolerance");
  nonNegative(weights.steps, "weight_steps");
  nonNegative(weights.height, "weight_height");
  nonNegative(weights.clearance, "weight_clearance");
  need(weights.steps + weights.height + weights.clearance > 0, "weight_steps",
       "at least one cost weight must be > 0", weights.steps);
  positive(minClearance, "min_clearance");
  positive(singleSupportDuration, "t_ss");
  nonNegative(doubleSupportDuration, "t_ds");
  need(astarWeight >= 1, "astar_weight", "must be >= 1", astarWeight);
  positive(astarPositionBin, "astar_position_bin");
  positive(astarYawBin, "astar_yaw_bin");
  need(astarMaxNodes >= 1, "astar_max_nodes", "must be >= 1", astarMaxNodes);
  if (catalogue.forSupport(Foot::Right).empty())
    throw InputError(source, "catalogue", "must hold at least one primitive");
}

void PlannerParameters::set(const std::string& key, const std::string& value,
                            const std::string& source) {
  for (const Key& k : keys()) {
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
  for (const Key& k : keys()) out.emplace_back(k.name, k.ref(copy));
  return out;
}

PlannerParameters parsePlannerParameters(const std::string& yamlText, const std::string& source,
                                         PlannerParameters base) {
  const YAML::Node root = parseYaml(yamlText, source);
  YamlMap m(root, source, "");
  for (const Key& k : keys())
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
  for (double* x : {&q.dxMinus, &q.dxPlus, &q.dyMinus, &q.dyPlus, &q.dzMinus, &q.dzPlus, &q.ell,
                    &q.hMin, &q.hMax, &q.dh, &q.zB, &q.hB, &q.rB, &q.rS, &q.zS, &q.rNeigh,
                    &q.pathBiasSigma, &q.astarPositionBin})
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
