#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "wos/core/error.hpp"
#include "wos/pipeline/run_outputs.hpp"

namespace wos::pipeline {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("wos_run_outputs_" + name);
  fs::remove_all(p);
  return p;
}

TEST(RunOutputs, CreatesTheDirectoryAndWritesItsFiles) {
  const fs::path root = scratch("create");
  const fs::path dir = root / "a" / "b";
  const RunOutputs out(dir.string());
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_EQ(out.directory(), dir);
  EXPECT_EQ(out.path("summary.json"), (dir / "summary.json").string());
  out.writeText("summary.json", "{\"ok\": true}\n");
  std::ifstream in(dir / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), "{\"ok\": true}\n");
  // An existing directory is reused.
  EXPECT_NO_THROW(RunOutputs{dir.string()});
  fs::remove_all(root);
}

TEST(RunOutputs, NamesTheDirectoryItCannotCreateOrTheFileItCannotWrite) {
  const fs::path root = scratch("refuse");
  fs::create_directories(root);
  { std::ofstream(root / "plain") << "a file, not a directory\n"; }
  try {
    RunOutputs bad((root / "plain" / "run").string());
    FAIL() << "a directory under a regular file was created";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plain"), std::string::npos) << e.what();
  }
  const RunOutputs out((root / "run").string());
  fs::create_directories(root / "run" / "taken");  // a directory where the file should go
  EXPECT_THROW(out.writeText("taken", "x"), InputError);
  fs::remove_all(root);
}

}  // namespace
}  // namespace wos::pipeline
