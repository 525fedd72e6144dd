#include "wos/core/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace wos {

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "<sequence of " + std::to_string(node.size()) + ">";
  return "<map>";
}

YAML::Node parseYaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, "",
                     "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                         std::to_string(e.mark.column + 1) + ": " + e.msg);
  }
}

std::string readTextFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

namespace {

// Levenshtein distance, for "did you mean" (keys are short).
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

YamlMap::YamlMap(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap())
    throw InputError(file_, path_.empty() ? "<root>" : path_, "expected a mapping",
                     describe(node_));
  // Keys are plain names, each once (YAML leaves a repeated key's meaning open; yaml-cpp kept the
  // first silently).
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar())
      throw InputError(file_, path_.empty() ? "<root>" : path_, "a key must be a plain name",
                       describe(it->first));
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second) fail(key, "duplicate key (given more than once)");
  }
}

std::string YamlMap::fieldPath(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlMap::fail(const std::string& key, const std::string& problem,
                   const std::string& value) const {
  throw InputError(file_, fieldPath(key), problem, value);
}

bool YamlMap::has(const std::string& key) {
  read_.insert(key);
  return static_cast<bool>(node_[key]);
}

const YAML::Node& YamlMap::require(const std::string& key) {
  read_.insert(key);
  scratch_.reset(node_[key]);
  if (!scratch_) {
    // A misspelt key is the likelier mistake: name it first.
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string other = it->first.Scalar();
      if (key.size() >= 4 && !read_.count(other) && editDistance(other, key) <= 2)
        fail(other, "unknown field (did you mean '" + key + "'?)");
    }
    fail(key, "missing required field");
  }
  return scratch_;
}

namespace {
double toNumber(const YAML::Node& n, const YamlMap& m, const std::string& key) {
  if (!n.IsScalar()) m.fail(key, "expected a number", describe(n));
  const std::string& s = n.Scalar();
  double v = 0.0;
  try {
    std::size_t used = 0;
    v = std::stod(s, &used);
    if (used != s.size()) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    // YAML spellings of special values are recognised so that we can refuse them by name.
    if (s == ".nan" || s == ".NaN" || s == ".NAN") m.fail(key, "NaN is not allowed", describe(n));
    if (s == ".inf" || s == "-.inf" || s == "+.inf" || s == ".Inf" || s == "-.Inf")
      m.fail(key, "infinity is not allowed", describe(n));
    m.fail(key, "expected a number", describe(n));
  }
  if (std::isnan(v)) m.fail(key, "NaN is not allowed", describe(n));
  if (!std::isfinite(v)) m.fail(key, "infinity is not allowed", describe(n));
  return v;
}
}  // namespace

double YamlMap::number(const std::string& key) {
  return toNumber(require(key), *this, key);
}

double YamlMap::number(const std::string& key, double fallback) {
  return has(key) ? number(key) : fallback;
}

std::optional<double> YamlMap::optionalNumber(const std::string& key) {
  if (!has(key)) return std::nullopt;
  return number(key);
}

long YamlMap::integer(const std::string& key) {
  const YAML::Node& n = require(key);
  const double v = toNumber(n, *this, key);
  if (v < 0 || std::floor(v) != v || v > 1e15)
    fail(key, "expected a non-negative integer", describe(n));
  return static_cast<long>(v);
}

long YamlMap::integer(const std::string& key, long fallback) {
  return has(key) ? integer(key) : fallback;
}

bool YamlMap::boolean(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  const YAML::Node& n = require(key);
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "yes") return true;
    if (s == "false" || s == "False" || s == "no") return false;
  }
  fail(key, "expected true or false", describe(n));
}

std::string YamlMap::string(const std::string& key) {
  const YAML::Node& n = require(key);
  if (!n.IsScalar()) fail(key, "expected a string", describe(n));
  return n.Scalar();
}

std::string YamlMap::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

std::vector<double> YamlMap::numberList(const std::string& key) {
  const YAML::Node n = require(key);
  if (!n.IsSequence() || n.size() == 0)
    fail(key, "expected a non-empty list of numbers", describe(n));
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(toNumber(n[i], *this, key + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<double> YamlMap::numbers(const std::string& key, std::size_t count) {
  const YAML::Node n = require(key);
  if (!n.IsSequence() || n.size() != count)
    fail(key, "expected a list of " + std::to_string(count) + " numbers", describe(n));
  return numberList(key);
}

Vec2 YamlMap::vec2(const std::string& key) {
  const auto v = numbers(key, 2);
  return {v[0], v[1]};
}

YamlMap YamlMap::map(const std::string& key) {
  const YAML::Node n = require(key);
  if (!n.IsMap()) fail(key, "expected a mapping", describe(n));
  return YamlMap(n, file_, fieldPath(key));
}

void YamlMap::sequence(const std::string& key,
                       const std::function<void(const YAML::Node&, const std::string&)>& fn,
                       bool allowEmpty) {
  const YAML::Node n = require(key);
  if (!n.IsSequence()) fail(key, "expected a list", describe(n));
  if (n.size() == 0 && !allowEmpty) fail(key, "expected a non-empty list", describe(n));
  for (std::size_t i = 0; i < n.size(); ++i)
    fn(n[i], fieldPath(key) + "[" + std::to_string(i) + "]");
}

YAML::Node YamlMap::node(const std::string& key) {
  return require(key);
}

std::vector<std::string> YamlMap::keys() const {
  std::vector<std::string> out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.Scalar());
  return out;
}

std::vector<std::string> YamlMap::stringList(const std::string& key, bool allowEmpty) {
  std::vector<std::string> out;
  sequence(
      key,
      [&](const YAML::Node& item, const std::string& itemPath) {
        if (!item.IsScalar() || item.Scalar().empty())
          throw InputError(file_, itemPath, "expected a name", describe(item));
        out.push_back(item.Scalar());
      },
      allowEmpty);
  return out;
}

void YamlMap::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (read_.count(key)) continue;
    std::string best;
    std::size_t bestDistance = 3;
    for (const std::string& known : read_)
      if (const std::size_t d = editDistance(key, known);
          key.size() >= 4 && known.size() >= 4 && d < bestDistance) {
        best = known;
        bestDistance = d;
      }
    fail(key, best.empty() ? "unknown field" : "unknown field (did you mean '" + best + "'?)");
  }
}

}  // namespace wos
