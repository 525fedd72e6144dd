// Bundled data by name (wos::resolveDataFile): a file given by path wins, then the bundled file
// of that name, also when a folder of that name is in the way; a folder alone is named as one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "wos/core/data_directory.hpp"
#include "wos/core/error.hpp"

using namespace wos;
namespace fs = std::filesystem;

TEST(DataDirectory, ABundledNameIsNotHiddenByAFolderOfThatName) {
  const fs::path d =
      fs::temp_directory_path() / ("wos_test_data_directory_" + std::to_string(::getpid()));
  fs::create_directories(d / "rod");  // e.g. the run directory of `wos walk rod -o rod`
  fs::create_directories(d / "nothing_bundled");
  std::ofstream(d / "mine.yaml") << "name: mine\n";
  const fs::path before = fs::current_path();
  fs::current_path(d);
  const std::string rod = resolveDataFile("rod", "scenarios", "scenario", "scenario");
  EXPECT_EQ(rod, dataDirectory() + "/scenarios/rod.yaml");
  EXPECT_EQ(resolveDataFile("mine.yaml", "scenarios", "scenario", "scenario"), "mine.yaml");
  try {
    resolveDataFile("nothing_bundled", "scenarios", "scenario", "scenario");
    ADD_FAILURE() << "a folder was taken as a scenario";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
  EXPECT_THROW(resolveDataFile("no_such_thing", "scenarios", "scenario", "scenario"), InputError);
  fs::current_path(before);
  fs::remove_all(d);
}
