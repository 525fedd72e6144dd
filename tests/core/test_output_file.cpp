// The output layer: atomic writes, inputs and devices refused, no temporary files left.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"

using namespace wos;
namespace fs = std::filesystem;

namespace {

fs::path dir() {
  const fs::path d =
      fs::temp_directory_path() / ("wos_test_output_file_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int temporaries(const fs::path& d) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(d))
    n += e.path().filename().string().rfind(".wos-tmp-", 0) == 0;
  return n;
}

}  // namespace

TEST(OutputFile, WritesAtomicallyAndKeepsTheOldFileOnFailure) {
  const fs::path d = dir(), p = d / "out.txt";
  writeTextFile(p.string(), "first\n", "-o");
  EXPECT_EQ(slurp(p), "first\n");
  {
    OutputFile f(p.string(), "-o");
    f.stream() << "half of the second";
    // Not committed (an exception on the way): the old content stays, the temporary goes.
  }
  EXPECT_EQ(slurp(p), "first\n");
  EXPECT_EQ(temporaries(d), 0);
  writeTextFile(p.string(), "second\n", "-o");
  EXPECT_EQ(slurp(p), "second\n");
  fs::remove_all(d);
}

TEST(OutputFile, RefusesInputsFoldersDevicesAndBadNames) {
  const fs::path d = dir(), in = d / "in.yaml";
  std::ofstream(in) << "x: 1\n";
  EXPECT_THROW(OutputFile(in.string(), "-o", {in.string()}), InputError);
  EXPECT_THROW(OutputFile((d / "." / "in.yaml").string(), "-o", {in.string()}), InputError);
  EXPECT_THROW(OutputFile(d.string(), "-o"), InputError);
  EXPECT_THROW(OutputFile("/dev/full", "-o"), InputError);
  EXPECT_THROW(OutputFile("/dev/zero", "-o"), InputError);
  EXPECT_THROW(OutputFile("", "-o"), InputError);
  EXPECT_THROW(OutputFile((d / "no" / "x.txt").string(), "-o"), InputError);
  EXPECT_THROW(OutputFile((d / std::string(256, 'a')).string(), "-o"), InputError);
  EXPECT_THROW(
      checkOutputPaths({{"-o", (d / "a.png").string()}, {"--png", (d / "a.png").string()}}),
      InputError);
  EXPECT_NO_THROW(
      checkOutputPaths({{"-o", (d / "a.json").string()}, {"--png", ""}}, {in.string(), ""}));
  EXPECT_EQ(slurp(in), "x: 1\n");
  EXPECT_EQ(temporaries(d), 0);
  fs::remove_all(d);
}

TEST(OutputFile, TheNullDeviceDiscardsAnOutputAndStaysADevice) {
  ASSERT_TRUE(isNullDevice("/dev/null"));
  EXPECT_FALSE(isNullDevice("/dev/full"));
  EXPECT_FALSE(isNullDevice(""));
  EXPECT_NO_THROW(checkOutputTarget("/dev/null", "-o"));
  OutputFile f("/dev/null", "-o");
  EXPECT_EQ(f.temporaryPath(), "/dev/null");
  f.stream() << "discarded\n";
  EXPECT_NO_THROW(f.commit());
  EXPECT_TRUE(fs::is_character_file("/dev/null"));  // not renamed over
  EXPECT_TRUE(isNullDevice("/dev/null"));
}

TEST(OutputFile, ASignalRemovesTheTemporaryFilesAndEndsTheProcessAsTheSignalWould) {
  const fs::path d = dir();
  for (const int sig : {SIGINT, SIGTERM}) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {  // the child: two outputs in progress when the signal comes
      removeTemporaryOutputsOnSignals();
      OutputFile a((d / "a.json").string(), "-o"), b((d / "b.png").string(), "--png");
      a.stream() << "half";
      if (temporaries(d) != 2) ::_exit(10);
      std::raise(sig);
      ::_exit(11);  // not reached: the default action ends the process
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status)) << "exit status " << WEXITSTATUS(status);
    if (WIFSIGNALED(status)) {
      EXPECT_EQ(WTERMSIG(status), sig);
    }
    EXPECT_EQ(temporaries(d), 0);
    EXPECT_FALSE(fs::exists(d / "a.json"));
  }
  fs::remove_all(d);
}
