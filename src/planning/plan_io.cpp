#include "wos/planning/plan_io.hpp"

#include <cmath>
#include <limits>
#include <unordered_map>

#include "wos/core/error.hpp"
#include "wos/core/json_file.hpp"
#include "wos/core/yaml_reader.hpp"
#include "wos/planning/astar_planner.hpp"

namespace wos::planning {
namespace {

nlohmann::json finiteOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json footstepsToJson(const FootstepPlan& plan) {
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t j = 0; j < plan.footsteps.size(); ++j) {
    const Footstep& f = plan.footsteps[j];
    a.push_back({{"foot", std::string(toString(f.foot))},
                 {"x", f.position.x()},
                 {"y", f.position.y()},
                 {"z", f.position.z()},
                 {"theta", f.theta},
                 {"t", plan.startTime(j + 1)}});
  }
  return a;
}

nlohmann::json stepsToJson(const FootstepPlan& plan, int samplesPerStep) {
  nlohmann::json a = nlohmann::json::array();
  const int n = std::max(2, samplesPerStep);
  for (std::size_t j = 0; j < plan.steps.size(); ++j) {
    const SwingTrajectory& s = plan.steps[j];
    nlohmann::json pts = nlohmann::json::array();
    for (int k = 0; k < n; ++k) {
      const double tau = static_cast<double>(k) / (n - 1);
      const SwingSample q = s.atPhase(tau);
      pts.push_back(
          {tau * s.singleSupportDuration, q.position.x(), q.position.y(), q.position.z(), q.theta});
    }
    a.push_back({{"from", j + 1},
                 {"to", j + 3},
                 {"foot", std::string(toString(s.from.foot))},
                 {"apex_height", s.apexHeight},
                 {"duration", s.duration()},
                 {"single_support", s.singleSupportDuration},
                 {"double_support", s.doubleSupportDuration},
                 {"start_time", plan.startTime(j + 1)},
                 {"points", pts}});
  }
  return a;
}

nlohmann::json treeToJson(const FootstepTree& tree) {
  nlohmann::json sup = nlohmann::json::array(), par = nlohmann::json::array();
  std::unordered_map<VertexId, int> id;
  int n = 0;
  tree.preorder(tree.root(), [&](VertexId v) {
    id[v] = n++;
    const Vertex& x = tree.vertex(v);
    sup.push_back({x.support.position.x(), x.support.position.y(), x.support.position.z(),
                   x.support.theta, std::string(toString(x.support.foot))});
    par.push_back(x.parent == kNoVertex ? -1 : id.at(x.parent));
  });
  const Footstep& rs = tree.swingOf(tree.root());
  return {{"root_swing",
           {rs.position.x(), rs.position.y(), rs.position.z(), rs.theta,
            std::string(toString(rs.foot))}},
          {"support", sup},
          {"parent", par}};
}

nlohmann::json planToJson(const PlannerBase& planner, PlannerStatus status, const PlanRunInfo& info,
                          bool withTree) {
  const PlannerStatistics s = planner.statistics();
  const auto plan = planner.bestPlan();
  nlohmann::json j;
  j["success"] = plan.has_value();
  j["status"] = toString(status);
  j["message"] = planner.message();
  j["planner"] = planner.name();
  j["scenario"] = info.scenario;
  j["criterion"] = toString(info.criterion);
  j["seed"] = info.seed;
  j["budget_s"] = info.budgetSeconds;
  j["iteration_budget"] = info.iterationBudget;
  j["cost"] = plan ? finiteOrNull(s.bestCost) : nlohmann::json(nullptr);
  j["steps_count"] = plan ? plan->stepCount() : 0;
  j["iterations"] = s.iterations;
  j["tree_size"] = s.treeSize;
  j["planning_time_s"] = s.planningSeconds;
  j["precompute_time_s"] = s.precomputeSeconds;
  j["footprint"] = {{"length", info.foot.length}, {"width", info.foot.width}};
  nlohmann::json params;
  for (const auto& [k, v] : info.parameters.scalars()) params[k] = v;
  params["catalogue"] = {{"forward", info.parameters.catalogue.forwardValues()},
                         {"lateral", info.parameters.catalogue.lateralValues()},
                         {"yaw", info.parameters.catalogue.yawValues()}};
  j["parameters"] = params;
  j["statistics"] = {{"rejected_r1", s.rejectedR1},
                     {"adjusted", s.adjusted},
                     {"rejected_r2", s.rejectedR2},
                     {"rejected_swing", s.rejectedSwing},
                     {"rejected_body", s.rejectedBody},
                     {"added", s.added},
                     {"better_parents", s.betterParents},
                     {"rewires", s.rewires},
                     {"removed", s.removed},
                     {"goal_vertices", s.goalVertices},
                     {"bytes_per_vertex", s.memory.bytesPerVertex()},
                     {"tree_bytes", s.memory.vertexBytes + s.memory.indexBytes}};
  j["footsteps"] = plan ? footstepsToJson(*plan) : nlohmann::json::array();
  j["steps"] = plan ? stepsToJson(*plan, info.samplesPerStep) : nlohmann::json::array();
  if (const auto* astar = dynamic_cast<const AStarFootstepPlanner*>(&planner))
    j["astar"] = {{"cost_lower_bound", finiteOrNull(astar->costLowerBound())},
                  {"kinematic_lower_bound", finiteOrNull(astar->kinematicLowerBound())},
                  {"exact_states", astar->exactStates()},
                  {"dead_ends", astar->deadEnds()}};
  if (withTree)
    if (const auto* rrt = dynamic_cast<const FootstepPlanner*>(&planner))
      j["tree"] = treeToJson(rrt->tree());
  return j;
}

FootstepPlan planFromJson(const nlohmann::json& j, const std::string& source) {
  FootstepPlan plan;
  if (!j.is_object()) throw InputError(source, "", "a plan must be a JSON object", j.type_name());
  for (const char* key : {"footsteps", "steps"})
    if (!j.contains(key) || !j[key].is_array())
      throw InputError(source, key, "must be a list",
                       j.contains(key) ? j[key].dump().substr(0, 40) : "missing");
  if (j["footsteps"].size() > FootstepPlan::kMaxSteps + 2)
    throw InputError(source, "footsteps", "more than 10,002 footsteps",
                     std::to_string(j["footsteps"].size()));
  try {
    for (const auto& f : j.at("footsteps")) {
      Footstep s;
      const std::string foot = f.at("foot").get<std::string>();
      if (foot != "L" && foot != "R")
        throw InputError(source, "footsteps[].foot", "must be L or R", foot);
      s.foot = foot == "L" ? Foot::Left : Foot::Right;
      s.position = Vec3(f.at("x").get<double>(), f.at("y").get<double>(), f.at("z").get<double>());
      s.theta = f.at("theta").get<double>();
      plan.footsteps.push_back(s);
    }
    const auto& steps = j.at("steps");
    for (std::size_t k = 0; k < steps.size(); ++k) {
      if (k + 2 >= plan.footsteps.size())
        throw InputError(source, "steps", "more steps than footsteps allow");
      SwingTrajectory t;
      t.from = plan.footsteps[k];
      t.to = plan.footsteps[k + 2];
      t.apexHeight = steps[k].at("apex_height").get<double>();
      // T_ss and T_ds; a hand-written plan may give only the total `duration` (T_ds = rest).
      t.singleSupportDuration = steps[k].value("single_support", t.singleSupportDuration);
      t.doubleSupportDuration = steps[k].value(
          "double_support", steps[k].value("duration", t.duration()) - t.singleSupportDuration);
      plan.steps.push_back(t);
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, "footsteps/steps", std::string("malformed plan: ") + e.what());
  }
  const std::string bad = plan.validate();
  if (!bad.empty() && !plan.footsteps.empty()) throw InputError(source, "footsteps", bad);
  return plan;
}

FootstepPlan loadPlanFile(const std::string& path, nlohmann::json* document) {
  nlohmann::json j = readJsonFile(path);
  FootstepPlan plan = planFromJson(j, path);
  if (document) *document = std::move(j);
  return plan;
}

}  // namespace wos::planning
