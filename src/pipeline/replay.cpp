#include "wos/pipeline/replay.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "wos/core/data_directory.hpp"
#include "wos/core/error.hpp"
#include "wos/core/footstep_plan.hpp"
#include "wos/core/json_file.hpp"
#include "wos/core/yaml_reader.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/sim/replay_model.hpp"
#include "wos/sim/simulation.hpp"
#include "wos/terrain/map_io.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kLoadedForce = 30.0;  // a foot's CoP is drawn above this normal force [N]

// Base64 (RFC 4648) of raw bytes: the page decodes it into typed arrays.
std::string base64(const void* data, std::size_t size) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned v = (static_cast<unsigned>(p[i]) << 16) |
                       (i + 1 < size ? static_cast<unsigned>(p[i + 1]) << 8 : 0u) |
                       (i + 2 < size ? static_cast<unsigned>(p[i + 2]) : 0u);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < size ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back(i + 2 < size ? kAlphabet[v & 63] : '=');
  }
  return out;
}

std::string floats(const std::vector<float>& v) {
  return base64(v.data(), v.size() * sizeof(float));
}

// A CSV file with a header line, read by column name (log.csv, trajectory.csv).
struct Csv {
  std::string path;
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;

  int column(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  }
  int require(const std::string& name) const {
    const int c = column(name);
    if (c < 0) throw InputError(path, name, "column missing (a run of an older wos?)");
    return c;
  }
};

std::vector<std::string> splitCommas(const std::string& line) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (true) {
    const std::size_t comma = line.find(',', at);
    out.push_back(line.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return out;
}

Csv readCsv(const std::string& path) {
  Csv csv;
  csv.path = path;
  std::istringstream in(readTextFile(path));
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw InputError(path, "", "empty file");
  csv.names = splitCommas(line);
  std::size_t lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    if (line.empty()) continue;
    const std::vector<std::string> cells = splitCommas(line);
    if (cells.size() != csv.names.size())
      throw InputError(path, "line " + std::to_string(lineNo),
                       "has " + std::to_string(cells.size()) + " fields, the header " +
                           std::to_string(csv.names.size()));
    std::vector<double> row(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      char* end = nullptr;
      row[i] = std::strtod(cells[i].c_str(), &end);
      if (end == cells[i].c_str() || *end != '\0')
        throw InputError(path, "line " + std::to_string(lineNo) + ", " + csv.names[i],
                         "not a number", cells[i]);
    }
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

const char* shapeName(sim::GeomShape s) {
  switch (s) {
    case sim::GeomShape::Plane:
      return "plane";
    case sim::GeomShape::Sphere:
      return "sphere";
    case sim::GeomShape::Capsule:
      return "capsule";
    case sim::GeomShape::Ellipsoid:
      return "ellipsoid";
    case sim::GeomShape::Cylinder:
      return "cylinder";
    case sim::GeomShape::Box:
      return "box";
    case sim::GeomShape::Mesh:
      return "mesh";
  }
  return "box";
}

json vec(const Vec3& v) {
  return json::array({v.x(), v.y(), v.z()});
}

// The scene and the robot: bodies, geoms, meshes and control-frame sites.
void addModel(const sim::ReplayModel& m, json& j) {
  j["bodies"] = m.bodies;
  j["geoms"] = json::array();
  for (const sim::ReplayGeom& g : m.geoms) {
    json o = {{"name", g.name},
              {"shape", shapeName(g.shape)},
              {"size", vec(g.size)},
              {"body", g.body},
              {"pos", vec(g.position)},
              {"quat", json::array({g.orientation.w(), g.orientation.x(), g.orientation.y(),
                                    g.orientation.z()})},
              {"rgba", json::array({g.rgba(0), g.rgba(1), g.rgba(2), g.rgba(3)})},
              {"robot", g.robot}};
    if (g.mesh >= 0) o["mesh"] = g.mesh;
    j["geoms"].push_back(std::move(o));
  }
  j["meshes"] = json::array();
  for (const sim::ReplayMesh& mesh : m.meshes) {
    std::vector<std::uint32_t> faces(mesh.faces.begin(), mesh.faces.end());
    j["meshes"].push_back({{"vertices", floats(mesh.vertices)},
                           {"faces", base64(faces.data(), faces.size() * sizeof(std::uint32_t))}});
  }
  j["sites"] = json::array();
  for (const sim::ReplaySite& s : m.sites)
    j["sites"].push_back({{"name", s.name}, {"body", s.body}, {"pos", vec(s.position)}});
}

// The swing paths of a plan.json's steps: the sampled points' x, y, z.
json swingPaths(const json& plan) {
  json paths = json::array();
  if (!plan.contains("steps") || !plan["steps"].is_array()) return paths;
  for (const json& step : plan["steps"]) {
    json path = json::array();
    if (step.contains("points") && step["points"].is_array())
      for (const json& p : step["points"])
        if (p.is_array() && p.size() >= 4)
          path.push_back(json::array({p[1].get<double>(), p[2].get<double>(), p[3].get<double>()}));
    paths.push_back(std::move(path));
  }
  return paths;
}

// An elevation map as the page draws it: heights (NaN unknown, -inf a hole) row by row in y.
json mapJson(const ElevationMap& map) {
  std::vector<float> heights;
  heights.reserve(static_cast<std::size_t>(map.cellsX()) * static_cast<std::size_t>(map.cellsY()));
  for (int iy = 0; iy < map.cellsY(); ++iy)
    for (int ix = 0; ix < map.cellsX(); ++ix) heights.push_back(map.at({ix, iy}));
  return {{"origin", json::array({map.origin().x(), map.origin().y()})},
          {"resolution", map.resolution()},
          {"cells", json::array({map.cellsX(), map.cellsY()})},
          {"heights", floats(heights)}};
}

json scenarioJson(const Scenario& s) {
  return {{"name", s.name},
          {"foot", {{"length", s.foot.length}, {"width", s.foot.width}}},
          {"goal", {{"x", s.goal.center.x()}, {"y", s.goal.center.y()}, {"radius", s.goal.radius}}},
          {"bounds",
           json::array({s.bounds.min.x(), s.bounds.min.y(), s.bounds.max.x(), s.bounds.max.y()})}};
}

std::string summaryString(const json& summary, const char* key, const std::string& fallback) {
  return summary.contains(key) && summary[key].is_string() ? summary[key].get<std::string>()
                                                           : fallback;
}

}  // namespace

json runReplayData(const std::string& runDir) {
  const fs::path dir(runDir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(runDir, "", "not a run directory (a folder)");
  const std::string summaryPath = (dir / "summary.json").string();
  const json summary = readJsonFile(summaryPath);
  if (!summary.is_object()) throw InputError(summaryPath, "", "not a JSON object");
  const std::string scenarioPath =
      summaryString(summary, "scenario_file", summaryString(summary, "scenario", ""));
  if (scenarioPath.empty())
    throw InputError(summaryPath, "scenario_file", "missing: not the summary of a walk");
  const std::string robotPath = summaryString(summary, "robot", sim::defaultRobotPath());
  const Scenario scenario = loadScenario(scenarioPath);
  const sim::Robot robot = sim::readRobot(robotPath);
  sim::Simulation sim(scenario, robot);
  const sim::ReplayModel model = sim::replayModel(sim);

  json j;
  j["format"] = "wos-replay";
  j["version"] = 1;
  j["kind"] = summary.contains("online") ? "online" : "walk";
  j["title"] = scenario.name + (j["kind"] == "online" ? " (on-line walk)" : " (walk)");
  j["summary"] = summary;
  j["scenario"] = scenarioJson(scenario);
  addModel(model, j);

  // The robot's poses from trajectory.csv (50 Hz).
  const Csv trajectory = readCsv((dir / "trajectory.csv").string());
  if (static_cast<int>(trajectory.names.size()) != 1 + model.nq)
    throw InputError(trajectory.path, "header",
                     "has " + std::to_string(trajectory.names.size() - 1) +
                         " qpos columns, the robot model " + std::to_string(model.nq));
  const std::size_t n = trajectory.rows.size();
  if (n == 0) throw InputError(trajectory.path, "", "no rows");
  std::vector<float> times, poses;
  times.reserve(n);
  poses.reserve(n * model.bodies.size() * 7);
  // Series at the same instants, from log.csv (one row per 10 ms).
  const Csv log = readCsv((dir / "log.csv").string());
  // A log row stamped t holds what was measured at the end of its MPC step, t + delta (the
  // simulator's state then, the sites of its last physics step): the row of frame T is T - delta.
  std::map<long, std::size_t> logRow;
  const int logT = log.require("t");
  for (std::size_t k = 0; k < log.rows.size(); ++k)
    logRow[std::lround(log.rows[k][static_cast<std::size_t>(logT)] * 1000.0)] = k;
  const double delta = log.rows.size() > 1 ? log.rows[1][static_cast<std::size_t>(logT)] -
                                                 log.rows[0][static_cast<std::size_t>(logT)]
                                           : 0.0;
  const auto columns = [&](std::initializer_list<const char*> names) {
    std::vector<int> c;
    for (const char* name : names) c.push_back(log.require(name));
    return c;
  };
  const std::vector<int> com = columns({"com_true_x", "com_true_y", "com_true_z"}),
                         comRef = columns({"com_ref_x", "com_ref_y", "com_ref_z"}),
                         zmpRef = columns({"zmp_x", "zmp_y", "zmp_z"}),
                         zmpMeasured =
                             columns({"zmp_measured_x", "zmp_measured_y", "zmp_measured_z"}),
                         box = columns({"box_x", "box_y", "box_z", "box_yaw"}),
                         forceL = columns({"left_force_x", "left_force_y", "left_force_z"}),
                         forceR = columns({"right_force_x", "right_force_y", "right_force_z"}),
                         copL = columns({"left_cop_x", "left_cop_y"}),
                         copR = columns({"right_cop_x", "right_cop_y"}),
                         feet = columns(
                             {"left_x", "left_y", "left_z", "right_x", "right_y", "right_z"});
  const int support = log.require("single_support");
  std::map<std::string, std::vector<float>> series;
  const auto put = [&](const std::string& name, const std::vector<double>* row,
                       const std::vector<int>& cols) {
    std::vector<float>& s = series[name];
    for (const int c : cols)
      s.push_back(row ? static_cast<float>((*row)[static_cast<std::size_t>(c)]) : kNaN);
  };
  Eigen::VectorXd q(model.nq);
  for (std::size_t k = 0; k < n; ++k) {
    const std::vector<double>& r = trajectory.rows[k];
    for (int i = 0; i < model.nq; ++i) q(i) = r[static_cast<std::size_t>(i + 1)];
    if (!q.allFinite())
      throw InputError(trajectory.path, "line " + std::to_string(k + 2), "not finite");
    times.push_back(static_cast<float>(r[0]));
    sim::appendBodyPoses(sim, r[0], q, poses);
    const auto it = logRow.find(std::lround((r[0] - delta) * 1000.0));
    const std::vector<double>* row = it == logRow.end() ? nullptr : &log.rows[it->second];
    put("com", row, com);
    put("com_ref", row, comRef);
    put("zmp_ref", row, zmpRef);
    put("zmp_measured", row, zmpMeasured);
    put("box", row, box);
    put("force_left", row, forceL);
    put("force_right", row, forceR);
    put("feet_logged", row, feet);
    series["single_support"].push_back(
        row ? static_cast<float>((*row)[static_cast<std::size_t>(support)]) : kNaN);
    // Each loaded foot's centre of pressure in the world, from its sole frame as posed here.
    for (int foot = 0; foot < 2; ++foot) {
      const control::Frame f = foot == 0 ? control::Frame::LeftSole : control::Frame::RightSole;
      const std::vector<int>& cop = foot == 0 ? copL : copR;
      const std::vector<int>& force = foot == 0 ? forceL : forceR;
      std::vector<float>& s = series[foot == 0 ? "cop_left" : "cop_right"];
      const bool loaded =
          row != nullptr && (*row)[static_cast<std::size_t>(force[2])] > kLoadedForce;
      if (!loaded) {
        s.insert(s.end(), {kNaN, kNaN, kNaN});
        continue;
      }
      const Vec3 local((*row)[static_cast<std::size_t>(cop[0])],
                       (*row)[static_cast<std::size_t>(cop[1])], 0.0);
      const Vec3 w = sim.framePosition(f) + sim.frameRotation(f) * local;
      s.insert(s.end(),
               {static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z())});
    }
  }
  j["frames"] = {{"count", n}, {"t", floats(times)}, {"poses", floats(poses)}};
  j["series"] = json::object();
  for (const auto& [name, values] : series) j["series"][name] = floats(values);
  j["box_size"] = json::array({0.05, 0.05, 0.05});
  if (summary.contains("gait") && summary["gait"].contains("box_size"))
    j["box_size"] = summary["gait"]["box_size"];

  // Footsteps and swing paths.
  const std::string footstepsPath = (dir / "footsteps.json").string();
  j["footsteps"] =
      fs::is_regular_file(footstepsPath, ec) ? readJsonFile(footstepsPath) : json::object();
  const std::string planPath = (dir / "plan.json").string();
  j["swings"] =
      fs::is_regular_file(planPath, ec) ? swingPaths(readJsonFile(planPath)) : json::array();

  // Events: lift-offs and touch-downs from the log, replans and stops, the end.
  j["events"] = json::array();
  for (std::size_t k = 1; k < log.rows.size(); ++k) {
    const double before = log.rows[k - 1][static_cast<std::size_t>(support)];
    const double now = log.rows[k][static_cast<std::size_t>(support)];
    const double t = log.rows[k][static_cast<std::size_t>(logT)];
    if (before < 0.5 && now > 0.5)
      j["events"].push_back({{"t", t}, {"kind", "liftoff"}, {"text", "lift-off"}});
    if (before > 0.5 && now < 0.5)
      j["events"].push_back({{"t", t}, {"kind", "touchdown"}, {"text", "touch-down"}});
  }
  // The planner invocations of an on-line run (replans.json, read below).
  const std::string replansPath = (dir / "replans.json").string();
  if (fs::is_regular_file(replansPath, ec)) {
    json replans = readJsonFile(replansPath);
    if (!replans.is_object() || !replans.contains("invocations") ||
        !replans["invocations"].is_array() || !replans.contains("cells"))
      throw InputError(replansPath, "invocations", "not the replans.json of an on-line walk");
    for (const json& inv : replans["invocations"]) {
      if (!inv.is_object() || !inv.contains("t") || !inv["t"].is_number())
        throw InputError(replansPath, "invocations[].t", "missing or not a number");
      j["events"].push_back(
          {{"t", inv["t"]},
           {"kind", inv.value("at_stop", false) ? "stop" : "replan"},
           {"text", "planner invocation for step " + std::to_string(inv.value("step", 0)) + ": " +
                        inv.value("outcome", std::string())}});
    }
    j["replans"] = std::move(replans);
  }
  const double end = times.back();
  if (summary.value("fell", false))
    j["events"].push_back({{"t", end},
                           {"kind", "fall"},
                           {"text", "fell: " + summaryString(summary, "fall_reason", "")}});
  else if (summary.value("reached_goal", false))
    j["events"].push_back({{"t", end}, {"kind", "goal"}, {"text", "goal reached"}});
  std::sort(j["events"].begin(), j["events"].end(), [](const json& a, const json& b) {
    return a["t"].get<double>() < b["t"].get<double>();
  });

  // The on-line map as the walk left it (drawn when there is no replans.json).
  const std::string mapPath = (dir / "map.json").string();
  if (fs::is_regular_file(mapPath, ec)) j["map"] = mapJson(loadElevationMap(mapPath));
  return j;
}

json planReplayData(const std::string& planPath, const std::string& scenarioPath, bool withTree) {
  json document;
  const FootstepPlan plan = planning::loadPlanFile(planPath, &document);
  const Scenario scenario = loadScenario(scenarioPath);
  const sim::Robot robot = sim::readRobot("");  // the default robot
  sim::Simulation sim(scenario, robot);
  const sim::ReplayModel model = sim::replayModel(sim);
  json j;
  j["format"] = "wos-replay";
  j["version"] = 1;
  j["kind"] = "plan";
  j["title"] = scenario.name + " (plan, " + std::to_string(plan.footsteps.size()) + " footsteps)";
  j["summary"] = json::object();
  for (const char* k :
       {"success", "cost", "iterations", "tree_size", "planning_time_s", "criterion", "seed"})
    if (document.contains(k)) j["summary"][k] = document[k];
  j["scenario"] = scenarioJson(scenario);
  addModel(model, j);
  // One frame: the robot standing at the start, as the walk begins.
  std::vector<float> poses;
  Eigen::VectorXd q, v;
  sim.getState(q, v);
  sim::appendBodyPoses(sim, 0.0, q, poses);
  j["frames"] = {{"count", 1}, {"t", floats({0.0f})}, {"poses", floats(poses)}};
  j["series"] = json::object();
  j["footsteps"] = {{"planned", planning::footstepsToJson(plan)}};
  j["swings"] = swingPaths(document);
  j["events"] = json::array();
  if (withTree && document.contains("tree")) j["tree"] = document["tree"];
  return j;
}

std::string threeJsDirectory() {
  const char* env = std::getenv("WOS_THREE_DIR");
  const std::string dir = env != nullptr && *env != '\0' ? env : "/usr/share/javascript/three";
  std::error_code ec;
  for (const char* f : {"three.min.js", "examples/js/controls/OrbitControls.js"})
    if (!fs::is_regular_file(fs::path(dir) / f, ec))
      throw InputError(dir, f,
                       "three.js not found (Debian package libjs-three; or set WOS_THREE_DIR)");
  return dir;
}

std::string replayHtml(const json& data) {
  const std::string viewer = dataDirectory() + "/viewer";
  std::string page = readTextFile(viewer + "/replay.html");
  const std::string three = threeJsDirectory();
  // Text inside <script> must not end it: the data's "<" (only ever inside JSON strings) are
  // written \u003c; a script file with "</script" or "<!--" in it is refused.
  const auto script = [](const std::string& path) {
    std::string text = readTextFile(path);
    std::string lower = text;
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower.find("</script") != std::string::npos || lower.find("<!--") != std::string::npos)
      throw InputError(path, "", "holds </script or <!--: cannot be inlined in the page");
    return text;
  };
  std::string dataText = data.dump();
  for (std::size_t at = dataText.find('<'); at != std::string::npos; at = dataText.find('<', at))
    dataText.replace(at, 1, "\\u003c");
  const std::map<std::string, std::string> parts = {
      {"<!--WOS:STYLE-->", readTextFile(viewer + "/replay.css")},
      {"<!--WOS:THREE-->", script(three + "/three.min.js")},
      {"<!--WOS:ORBIT-->", script(three + "/examples/js/controls/OrbitControls.js")},
      {"<!--WOS:DATA-->", dataText},
      {"<!--WOS:SCRIPT-->", script(viewer + "/replay.js")},
  };
  for (const auto& [marker, text] : parts) {
    const std::size_t at = page.find(marker);
    if (at == std::string::npos)
      throw InputError(viewer + "/replay.html", marker, "marker missing from the page template");
    page.replace(at, marker.size(), text);
  }
  return page;
}

}  // namespace wos::pipeline
