#include "wos/planning/benchmark.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <map>
#include <tuple>

namespace wos::planning {

nlohmann::json BenchmarkRecord::toJson() const {
  return {{"scenario", scenario},
          {"planner", planner},
          {"criterion", criterion},
          {"budget_s", budgetSeconds},
          {"weight", weight},
          {"seed", seed},
          {"success", success},
          {"cost", success ? nlohmann::json(cost) : nlohmann::json(nullptr)},
          {"iterations", iterations},
          {"tree_size", treeSize},
          {"planning_time_s", planningSeconds},
          {"bytes_per_vertex", bytesPerVertex},
          {"parameters", parameters}};
}

BenchmarkRecord BenchmarkRecord::fromJson(const nlohmann::json& j) {
  BenchmarkRecord r;
  r.scenario = j.at("scenario").get<std::string>();
  r.planner = j.at("planner").get<std::string>();
  r.criterion = j.at("criterion").get<std::string>();
  r.budgetSeconds = j.at("budget_s").get<double>();
  r.weight = j.value("weight", 0.0);
  r.seed = j.at("seed").get<std::uint64_t>();
  r.success = j.at("success").get<bool>();
  r.cost = r.success ? j.at("cost").get<double>() : 0.0;
  r.iterations = j.at("iterations").get<std::uint64_t>();
  r.treeSize = j.at("tree_size").get<std::uint64_t>();
  r.planningSeconds = j.at("planning_time_s").get<double>();
  r.bytesPerVertex = j.value("bytes_per_vertex", 0.0);
  r.parameters = j.value("parameters", std::string());
  return r;
}

std::string markdownTables(const std::vector<BenchmarkRecord>& records) {
  // planner, criterion, weight, parameters
  using TableKey = std::tuple<std::string, std::string, double, std::string>;
  using RowKey = std::pair<std::string, double>;  // scenario, budget
  std::vector<TableKey> tables;
  std::map<TableKey, std::vector<RowKey>> rows;
  std::map<std::pair<TableKey, RowKey>, std::vector<const BenchmarkRecord*>> cells;
  for (const BenchmarkRecord& r : records) {
    const TableKey t{r.planner, r.criterion, r.planner == "astar" ? r.weight : 0.0, r.parameters};
    const RowKey k{r.scenario, r.budgetSeconds};
    if (std::find(tables.begin(), tables.end(), t) == tables.end()) tables.push_back(t);
    auto& rs = rows[t];
    if (std::find(rs.begin(), rs.end(), k) == rs.end()) rs.push_back(k);
    cells[{t, k}].push_back(&r);
  }
  std::string out;
  for (const TableKey& t : tables) {
    const auto& [planner, criterion, weight, parameters] = t;
    out += planner == "astar"
               ? fmt::format("\n**Weighted A\\*, w = {}, criterion: {}**", weight, criterion)
               : fmt::format("\n**RRT\\* planner, criterion: {}**", criterion);
    out += parameters.empty() ? "\n\n" : fmt::format(" (parameters: {})\n\n", parameters);
    out +=
        "| Scenario | Time budget [s] | Avg cost | Min cost | Max cost | Iters | Tree size | "
        "Successes | Iters/s | B/vertex |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    std::string last;
    for (const RowKey& k : rows[t]) {
      const auto& rs = cells[{t, k}];
      double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo, it = 0, size = 0;
      double itAll = 0, secAll = 0, bpv = 0;
      int ok = 0;
      for (const BenchmarkRecord* r : rs) {
        itAll += static_cast<double>(r->iterations);
        secAll += r->planningSeconds;
        bpv += r->bytesPerVertex;
        if (!r->success) continue;
        ++ok;
        sum += r->cost;
        lo = std::min(lo, r->cost);
        hi = std::max(hi, r->cost);
        it += static_cast<double>(r->iterations);
        size += static_cast<double>(r->treeSize);
      }
      const std::string name = k.first == last ? "" : "*" + k.first + "*";
      last = k.first;
      const auto num = [&](double v) { return ok ? fmt::format("{:.3f}", v) : std::string("-"); };
      out += fmt::format(
          "| {} | {} | {} | {} | {} | {} | {} | {}/{} | {:.0f} | {:.0f} |\n", name, k.second,
          ok ? num(sum / ok) : "Fail", num(lo), num(hi),
          ok ? fmt::format("{:.1f}", it / ok) : fmt::format("({:.1f})", itAll / rs.size()),
          ok ? fmt::format("{:.1f}", size / ok) : "-", ok, rs.size(),
          secAll > 0 ? itAll / secAll : 0.0, bpv / static_cast<double>(rs.size()));
    }
  }
  return out;
}

}  // namespace wos::planning
