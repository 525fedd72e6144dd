// `wos import KIND INPUT -o OUT.json` end to end: the map files and picture it writes, planning on
// the result with `wos plan --map`, bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "import_worlds.hpp"
#include "wos/terrain/map_io.hpp"
#include "wos/terrain/scenario.hpp"
#include "wos_test_cli.hpp"
#include "wos_test_png.hpp"
#include "wos_test_temp.hpp"

namespace wos {
namespace {

namespace fs = std::filesystem;

fs::path dir() {
  return test::tempDir("wos_test_cli_import");
}

// The path in single quotes, for the shell.
std::string q(const fs::path& p) {
  return test::shellQuoted(p.string());
}

const std::string kSpacious = std::string(WOS_SOURCE_DIR) + "/data/scenarios/spacious.yaml";

TEST(CliImport, HeightmapWritesTheMapAndItsPicture) {
  const fs::path yaml = itest::writeStairsHeightmap(dir());
  const fs::path out = dir() / "stairs-map.json";
  fs::remove(out);
  fs::remove(dir() / "stairs-map.elevation.png");
  // -o beside the image with its name: the default picture (OUT.elevation.png) is not the image.
  ASSERT_EQ(test::runWos("import heightmap " + q(yaml) + " -o " + q(dir() / "stairs.json")), 0);
  ASSERT_EQ(test::runWos("import heightmap " + q(yaml) + " -o " + q(out)), 0);
  const ElevationMap m = loadElevationMap(out.string());
  const ElevationMap truth = buildElevationMap(itest::stairsWorld());
  ASSERT_EQ(m.cellsX(), truth.cellsX());
  EXPECT_NEAR(m.elevation(Vec2(2.2, 1.5)), 0.16, 1e-6);
  EXPECT_TRUE(ElevationMap::isUnknown(m.elevation(Vec2(3.9, 0.1))));  // nodata corner
  const auto [w, h] = test::pngSize(dir() / "stairs-map.elevation.png");
  EXPECT_GT(w, 400);
  EXPECT_GT(h, 300);
  // The PNG given instead of its sidecar; a coarser resolution.
  ASSERT_EQ(test::runWos("import heightmap " + q(dir() / "stairs.png") + " -o " +
                         q(dir() / "coarse.json") + " --resolution 0.04 --png " +
                         q(dir() / "coarse.svg")),
            0);
  EXPECT_EQ(loadElevationMap((dir() / "coarse.json").string()).cellsX(), 100);
}

TEST(CliImport, MeshOfSpaciousIsPlannedWithPlanMap) {
  const fs::path stl = itest::writeSpaciousStl(dir(), kSpacious);
  const fs::path out = dir() / "spacious-map.json";
  ASSERT_EQ(test::runWos("import mesh " + q(stl) + " -o " + q(out)), 0);
  ASSERT_EQ(test::runWos("plan " + q(kSpacious) + " --map " + q(out) +
                         " --iterations 30000 --budget 600 -o " + q(dir() / "plan.json")),
            0);
}

TEST(CliImport, BadInputExitsWithOne) {
  const fs::path yaml = itest::writeStairsHeightmap(dir());
  const std::string out = " -o " + q(dir() / "bad.json");
  EXPECT_EQ(test::runWos("import lidar " + q(yaml) + out), 1);                 // unknown kind
  EXPECT_EQ(test::runWos("import mesh " + q(dir() / "absent.stl") + out), 1);  // no file
  EXPECT_EQ(test::runWos("import heightmap " + q(yaml) + " -o " + q(dir() / "bad.npy")), 1);
  EXPECT_EQ(test::runWos("import heightmap " + q(yaml) + " -o " + q(yaml)), 1);  // an input
  EXPECT_EQ(test::runWos("import heightmap " + q(yaml) + out + " --resolution 0"), 1);
  EXPECT_EQ(test::runWos("import heightmap " + q(yaml) + out + " --bounds 0 0 nan 1"), 1);
  std::ofstream(dir() / "cut.ply") << "ply\nformat binary_little_endian 1.0\nelement vertex 9\n"
                                      "property float x\nproperty float y\nproperty float z\n"
                                      "end_header\n0123456789";
  EXPECT_EQ(test::runWos("import cloud " + q(dir() / "cut.ply") + out), 1);
  std::ofstream(dir() / "points.xyz") << "0 0 0\n";
  EXPECT_EQ(test::runWos("import cloud " + q(dir() / "points.xyz") + out), 1);
  EXPECT_EQ(test::runWos("import geotiff " + q(yaml) + out), 1);  // not a raster
}

}  // namespace
}  // namespace wos
