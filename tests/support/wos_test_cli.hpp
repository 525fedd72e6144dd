#pragma once
/// @file wos_test_cli.hpp
/// Running the built `wos` binary from a test (WOS_BINARY must be defined to its path).

#include <sys/wait.h>

#include <cstdlib>
#include <string>

namespace wos::test {

/// `path` in single quotes, for the shell (appended, not concatenated: GCC 12's -Wrestrict
/// false positive on "'" + std::string).
inline std::string shellQuoted(const std::string& path) {
  std::string s(1, '\'');
  s.append(path);
  s.push_back('\'');
  return s;
}

/// Runs `wos ARGS` (output discarded) and returns its exit code (-1 if it did not exit normally).
inline int runWos(const std::string& args) {
  const std::string cmd = std::string("'") + WOS_BINARY + "' " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace wos::test
