#include "bench_common.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "wos/core/data_directory.hpp"
#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/planning/planner_factory.hpp"
#include "wos/sim/mujoco_handles.hpp"

namespace wos::cli {

namespace fs = std::filesystem;

std::string defaultPlanDirectory() {
  return dataDirectory() + "/plans/walks";
}

std::vector<StoredPlan> listPlans(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "--plans", "not a directory");
  std::vector<StoredPlan> plans;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    // NAME_seedN.json: NAME non-empty, N one or more digits.
    const std::string file = e.path().filename().string();
    const std::string suffix = ".json";
    const std::size_t at = file.rfind("_seed");
    if (!e.is_regular_file() || at == std::string::npos || at == 0 ||
        file.size() <= suffix.size() ||
        file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string digits = file.substr(at + 5, file.size() - suffix.size() - at - 5);
    if (digits.empty() || digits.size() > 9 ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
      continue;
    plans.push_back({file.substr(0, at), std::stoi(digits), e.path().string()});
  }
  if (plans.empty()) throw InputError(dir, "--plans", "no NAME_seedN.json plan in the directory");
  std::sort(plans.begin(), plans.end(), [&](const StoredPlan& a, const StoredPlan& b) {
    return storedPlanBefore(a.scenario, a.seed, b.scenario, b.seed);
  });
  return plans;
}

bool storedPlanBefore(const std::string& a, int seedA, const std::string& b, int seedB) {
  // The order of docs/benchmarks.md: the paper's scenarios in the paper's order, then the rest.
  static const std::vector<std::string> order{"rod", "ditch", "corridor", "maze", "spacious"};
  const auto rank = [&](const std::string& s) {
    return static_cast<std::size_t>(std::find(order.begin(), order.end(), s) - order.begin());
  };
  if (rank(a) != rank(b)) return rank(a) < rank(b);
  if (a != b) return a < b;
  return seedA < seedB;
}

WalkablePlan loadStoredPlan(const StoredPlan& p) {
  WalkablePlan w;
  w.scenario = p.scenario;
  w.seed = p.seed;
  w.path = p.path;
  w.scenarioFile = planning::resolveScenario(p.scenario);
  w.world = loadScenario(w.scenarioFile);
  w.plan = planning::loadPlanFile(p.path);
  return w;
}

nlohmann::json walkAndRecord(const WalkablePlan& p, const sim::Robot& robot,
                             const pipeline::WalkLoopOptions& loop,
                             pipeline::WalkSummary* summary) {
  std::vector<pipeline::WalkLogRow> log;
  const pipeline::WalkSummary s = pipeline::walkPlan(p.world, robot, p.plan, loop, &log);
  if (summary != nullptr) *summary = s;
  return walkRecord(p.scenario, p.scenarioFile, p.seed, p.path, s, log, loop);
}

JsonLinesWriter::JsonLinesWriter(const std::string& path, const std::string& option,
                                 const std::vector<std::string>& inputs) {
  checkOutputTarget(path, option, inputs);
  out_.open(path);
  if (!out_) throw InputError(path, option, "cannot write the file");
}

void JsonLinesWriter::write(const nlohmann::json& record) {
  std::lock_guard<std::mutex> lock(mutex_);
  out_ << record.dump() << "\n";
  out_.flush();
}

Shard parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const auto number = [&](const std::string& s, std::size_t& out) {
    if (s.empty() || s.size() > 9 ||
        !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return false;
    out = static_cast<std::size_t>(std::stoul(s));
    return true;
  };
  Shard s;
  if (slash == std::string::npos || !number(text.substr(0, slash), s.index) ||
      !number(text.substr(slash + 1), s.count) || s.count < 1 || s.index >= s.count)
    throw InputError("command line", "--shard", "expected I/N with 0 <= I < N", text);
  return s;
}

double frictionQuantile(const std::vector<pipeline::WalkLogRow>& log, double q) {
  if (log.empty()) return 0.0;
  std::vector<double> r;
  r.reserve(log.size());
  for (const pipeline::WalkLogRow& row : log) r.push_back(row.frictionRatio);
  const auto k = static_cast<std::size_t>(q * static_cast<double>(r.size() - 1));
  std::nth_element(r.begin(), r.begin() + static_cast<std::ptrdiff_t>(k), r.end());
  return r[k];
}

nlohmann::json walkRecord(const std::string& scenario, const std::string& scenarioFile, int seed,
                          const std::string& planPath, const pipeline::WalkSummary& s,
                          const std::vector<pipeline::WalkLogRow>& log,
                          const pipeline::WalkLoopOptions& loop) {
  pipeline::WalkRequest request;
  request.loop = loop;
  request.scenarioPath = scenarioFile;
  request.planPath = planPath;
  request.seed = static_cast<std::uint64_t>(seed);
  nlohmann::json j = nlohmann::json::parse(pipeline::summaryJson(s, request));
  // The planner fields of a request describe a walk that plans; these walks take given plans.
  for (const char* key : {"criterion", "budget_s", "body_radius_m", "footprint_margin_m"})
    j.erase(key);
  j["scenario"] = scenario;
  j["scenario_file"] = scenarioFile;
  j["friction_ratio_p99"] = frictionQuantile(log, 0.99);
  j["friction_ratio_median"] = frictionQuantile(log, 0.5);
  return j;
}

void readJsonLines(const std::vector<std::string>& files, const std::string& option,
                   const std::function<void(const nlohmann::json&)>& each) {
  for (const std::string& f : files) {
    std::ifstream in(f);
    if (!in) throw InputError(f, option, "cannot read the file");
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty()) continue;
      try {
        each(nlohmann::json::parse(line));
      } catch (const nlohmann::json::exception& e) {
        throw InputError(f, "line " + std::to_string(n), std::string("bad record: ") + e.what());
      } catch (const std::invalid_argument& e) {
        throw InputError(f, "line " + std::to_string(n), std::string("bad record: ") + e.what());
      }
    }
  }
}

std::string capitalised(std::string s) {
  if (!s.empty()) s[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(s[0])));
  return s;
}

std::string goalCell(const nlohmann::json& r) {
  if (r.value("fell", false)) return "no (fell: " + r.value("fall_reason", std::string()) + ")";
  return r.value("reached_goal", false) ? "yes" : "no";
}

}  // namespace wos::cli
