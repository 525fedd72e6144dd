#pragma once
/// @file yaml_reader.hpp
/// Strict reading of YAML configuration: every field is typed and checked, NaN and infinity are
/// refused, an unknown key is an error. Errors name the file, the field path and the value.

#include <yaml-cpp/yaml.h>

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "wos/core/error.hpp"
#include "wos/core/types.hpp"

namespace wos {

/// A read-only view of one YAML mapping that records which keys were read; finish() rejects the
/// rest. Use one per mapping: `YamlMap m(node, file, "patches[2]"); m.number("height");
/// m.finish();`
class YamlMap {
 public:
  /// Wraps `node`, which must be a mapping (else InputError naming `path`).
  YamlMap(const YAML::Node& node, std::string file, std::string path);

  /// True if `key` is present (and marks it as known).
  bool has(const std::string& key);
  /// A finite number; throws if missing, not a number, NaN or infinite.
  double number(const std::string& key);
  /// A finite number or `fallback` if the key is absent.
  double number(const std::string& key, double fallback);
  /// A finite number if present.
  std::optional<double> optionalNumber(const std::string& key);
  /// A non-negative integer.
  long integer(const std::string& key);
  /// A non-negative integer or `fallback` if the key is absent.
  long integer(const std::string& key, long fallback);
  /// A boolean or `fallback` if the key is absent.
  bool boolean(const std::string& key, bool fallback);
  /// A string.
  std::string string(const std::string& key);
  /// A string or `fallback` if the key is absent.
  std::string string(const std::string& key, const std::string& fallback);
  /// A list of exactly `n` finite numbers.
  std::vector<double> numbers(const std::string& key, std::size_t n);
  /// A list of finite numbers of any non-zero length.
  std::vector<double> numberList(const std::string& key);
  /// [x, y] as a Vec2.
  Vec2 vec2(const std::string& key);
  /// A nested mapping.
  YamlMap map(const std::string& key);
  /// Calls `fn(item, itemPath)` for each element of a sequence (must be a non-empty sequence unless
  /// `allowEmpty`).
  void sequence(const std::string& key,
                const std::function<void(const YAML::Node&, const std::string&)>& fn,
                bool allowEmpty = false);
  /// The node under `key` as it is (marks the key as read), for a part another reader parses.
  YAML::Node node(const std::string& key);
  /// Every key of the mapping, in file order (for mappings whose keys are names of the user's,
  /// such as joint names).
  std::vector<std::string> keys() const;
  /// A list of strings (each a YAML scalar); non-empty unless `allowEmpty`.
  std::vector<std::string> stringList(const std::string& key, bool allowEmpty = false);
  /// Throws InputError on the first key that was never read.
  void finish() const;

  /// The file name used in errors.
  const std::string& file() const { return file_; }
  /// The dotted path of this mapping ("" at the root).
  const std::string& path() const { return path_; }
  /// The dotted path of `key` inside this mapping.
  std::string fieldPath(const std::string& key) const;
  /// Throws an InputError about `key` with the given problem and value.
  [[noreturn]] void fail(const std::string& key, const std::string& problem,
                         const std::string& value = {}) const;

 private:
  const YAML::Node& require(const std::string& key);
  YAML::Node node_;
  std::string file_, path_;
  std::set<std::string> read_;
  YAML::Node scratch_;
};

/// Parses YAML text; a syntax error becomes an InputError naming `file`, the line and column.
YAML::Node parseYaml(const std::string& text, const std::string& file);
/// Reads a whole file; a missing or unreadable file is an InputError.
std::string readTextFile(const std::string& path);
/// A YAML scalar as text, for messages ("<sequence>" or "<map>" for collections).
std::string describe(const YAML::Node& node);

}  // namespace wos
