#pragma once
/// @file wos_test_temp.hpp
/// A per-suite temporary directory for files written by tests.

#include <filesystem>
#include <functional>
#include <string>
#include <system_error>
#include <utility>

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

/// f() run with the temporary directory as the working directory (files a test reads must then
/// be found from their own paths, as a user's from anywhere); the working directory is restored
/// afterwards, also when f throws. Returns what f returns.
template <typename F>
auto fromAnotherDirectory(F&& f) {
  struct Restore {
    std::filesystem::path cwd = std::filesystem::current_path();
    ~Restore() {
      std::error_code ec;
      std::filesystem::current_path(cwd, ec);
    }
  } restore;
  std::filesystem::current_path(std::filesystem::temp_directory_path());
  return std::forward<F>(f)();
}

}  // namespace wos::test
