#pragma once
/// @file wos_test_temp.hpp
/// A per-suite temporary directory for files written by tests.

#include <filesystem>
#include <functional>
#include <string>
#include <system_error>

namespace wos::test {

/// The directory <tmp>/<suite>-<h>, created if missing; h identifies the build tree the test
/// binary lives in (a hash of its directory), so that test runs of different clones or build
/// directories on one machine never share (and delete) each other's files, while repeated runs of
/// one build reuse theirs.
inline std::filesystem::path tempDir(const std::string& suite) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::size_t h = std::hash<std::string>{}(ec ? std::string() : exe.parent_path().string());
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (suite + "-" + std::to_string(h % 1000000007u));
  std::filesystem::create_directories(dir);
  return dir;
}

/// The path <tmp>/<suite>-<h>/<name> (the directory is created).
inline std::filesystem::path tempFile(const std::string& suite, const std::string& name) {
  return tempDir(suite) / name;
}

}  // namespace wos::test
