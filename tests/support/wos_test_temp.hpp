#pragma once
/// @file wos_test_temp.hpp
/// A per-suite temporary directory for files written by tests.

#include <filesystem>
#include <string>

namespace wos::test {

/// The directory <tmp>/<suite>, created if missing.
inline std::filesystem::path tempDir(const std::string& suite) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / suite;
  std::filesystem::create_directories(dir);
  return dir;
}

/// The path <tmp>/<suite>/<name> (the directory is created).
inline std::filesystem::path tempFile(const std::string& suite, const std::string& name) {
  return tempDir(suite) / name;
}

}  // namespace wos::test
