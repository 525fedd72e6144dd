#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "import_test_util.hpp"
#include "import_worlds.hpp"
#include "wos/core/error.hpp"
#include "wos/core/yaml_reader.hpp"
#include "wos/import/heightmap.hpp"
#include "wos_test_temp.hpp"

using namespace wos;
using namespace wos::importer;

namespace {

std::filesystem::path dir() {
  return wos::test::tempDir("import-heightmap");
}

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

}  // namespace

TEST(Heightmap, StairsPngEqualsTheRasterisedScenarioCellByCell) {
  const auto yaml = itest::writeStairsHeightmap(dir());
  const ElevationMap map = importHeightmap(yaml.string());
  const ElevationMap truth = buildElevationMap(itest::stairsWorld());
  ASSERT_EQ(map.cellsX(), truth.cellsX());
  ASSERT_EQ(map.cellsY(), truth.cellsY());
  EXPECT_NEAR(map.origin().x(), truth.origin().x(), 1e-12);
  EXPECT_NEAR(map.origin().y(), truth.origin().y(), 1e-12);
  int unknown = 0, compared = 0;
  for (int ix = 0; ix < map.cellsX(); ++ix)
    for (int iy = 0; iy < map.cellsY(); ++iy) {
      const Vec2 c = map.center({ix, iy});
      if (c.x() > 3.6 && c.y() < 0.4) {  // the nodata corner stays unknown
        EXPECT_TRUE(ElevationMap::isUnknown(map.at({ix, iy}))) << ix << " " << iy;
        ++unknown;
        continue;
      }
      ASSERT_NEAR(map.at({ix, iy}), truth.at({ix, iy}), 1e-6) << "cell " << ix << ", " << iy;
      ++compared;
    }
  EXPECT_EQ(unknown, 20 * 20);
  EXPECT_EQ(compared, 200 * 150 - 400);
}

TEST(Heightmap, StairsPngIsPlannedToTheGoalWithAFeasiblePlan) {
  const auto yaml = itest::writeStairsHeightmap(dir());
  const ElevationMap map = importHeightmap(yaml.string());
  const Scenario s = itest::stairsWorld();
  const auto plan = itest::planOn(s, map, 20000);
  ASSERT_TRUE(plan.has_value());
  EXPECT_TRUE(s.goal.contains(plan->footsteps.back().xy()));
  EXPECT_EQ(itest::violationsOn(buildElevationMap(s), *plan, s.foot), "");
}

TEST(Heightmap, RowZeroIsTheMaximumYAndTheOriginTheLowerLeftCorner) {
  // 3 x 2 pixels of 0.05 m at origin (1, 2): only the top-left pixel (row 0, column 0) is high.
  itest::writeGrayPng(dir() / "corner.png", 3, 2, 8, {200, 0, 0, 0, 0, 0});
  writeText(dir() / "corner.yaml",
            "resolution: 0.05\norigin: [1, 2]\nheight_scale: 0.01\nheight_offset: -0.5\n");
  const ElevationMap m = importHeightmap((dir() / "corner.yaml").string());
  ASSERT_EQ(m.cellsX(), 3);
  ASSERT_EQ(m.cellsY(), 2);
  EXPECT_NEAR(m.origin().x(), 1.0, 1e-12);
  EXPECT_NEAR(m.origin().y(), 2.0, 1e-12);
  EXPECT_NEAR(m.elevation(Vec2(1.025, 2.075)), 1.5, 1e-6);  // top-left: min x, max y
  EXPECT_NEAR(m.elevation(Vec2(1.025, 2.025)), -0.5, 1e-6);
  EXPECT_NEAR(m.elevation(Vec2(1.125, 2.075)), -0.5, 1e-6);
}

TEST(Heightmap, FinerPixelsResampleToTheMaximumSoThinWallsStay) {
  // 0.01 m pixels imported at 0.02 m: each cell is the max of its 2 x 2 pixels, which for the
  // grid-aligned stairs is buildElevationMap's rule (highest patch overlapping the cell).
  const auto yaml = itest::writeStairsHeightmap(dir(), "fine", 0.01);
  const ElevationMap map = importHeightmap(yaml.string(), {.resolution = 0.02, .bounds = {}});
  const ElevationMap truth = buildElevationMap(itest::stairsWorld());
  ASSERT_EQ(map.cellsX(), truth.cellsX());
  ASSERT_EQ(map.cellsY(), truth.cellsY());
  for (int ix = 0; ix < map.cellsX(); ++ix)
    for (int iy = 0; iy < map.cellsY(); ++iy)
      if (!ElevationMap::isUnknown(map.at({ix, iy}))) {
        ASSERT_NEAR(map.at({ix, iy}), truth.at({ix, iy}), 1e-6) << ix << " " << iy;
      }
  // A wall one 0.01 m pixel wide survives resampling to 0.04 m cells.
  std::vector<std::uint16_t> px(40 * 40, 0);
  for (int row = 0; row < 40; ++row) px[row * 40 + 17] = 100;
  itest::writeGrayPng(dir() / "wall.png", 40, 40, 8, px);
  writeText(dir() / "wall.yaml", "resolution: 0.01\norigin: [0, 0]\nheight_scale: 0.01\n");
  const ElevationMap coarse =
      importHeightmap((dir() / "wall.yaml").string(), {.resolution = 0.04, .bounds = {}});
  ASSERT_EQ(coarse.cellsX(), 10);
  for (int iy = 0; iy < 10; ++iy) {
    EXPECT_NEAR(coarse.at({4, iy}), 1.0, 1e-6);  // x in [0.16, 0.20) holds the wall pixel 17
    EXPECT_NEAR(coarse.at({3, iy}), 0.0, 1e-6);
  }
}

TEST(Heightmap, BoundsCropOrExtendAndCellsBeyondTheImageStayUnknown) {
  const auto yaml = itest::writeStairsHeightmap(dir());
  const ElevationMap m =
      importHeightmap(yaml.string(), {.resolution = {}, .bounds = Bounds{Vec2(1, -1), Vec2(5, 2)}});
  EXPECT_TRUE(ElevationMap::isUnknown(m.elevation(Vec2(4.5, 1.0))));  // beyond the image
  EXPECT_TRUE(ElevationMap::isUnknown(m.elevation(Vec2(2.0, -0.5))));
  EXPECT_NEAR(m.elevation(Vec2(2.1, 1.0)), 0.16, 1e-6);
  EXPECT_NEAR(m.origin().x(), 1.0, 1e-12);
}

TEST(Heightmap, HoleValueBecomesAHole) {
  itest::writeGrayPng(dir() / "hole.png", 2, 1, 8, {0, 9});
  writeText(dir() / "hole.yaml", "resolution: 0.1\norigin: [0, 0]\nheight_scale: 0.01\nhole: 0\n");
  const ElevationMap m = importHeightmap((dir() / "hole.yaml").string());
  EXPECT_TRUE(ElevationMap::isHole(m.at({0, 0})));
  EXPECT_NEAR(m.at({1, 0}), 0.09, 1e-6);
}

TEST(Heightmap, BadInputIsAnInputErrorNamingTheField) {
  itest::writeGrayPng(dir() / "ok.png", 4, 4, 16, std::vector<std::uint16_t>(16, 5));
  const auto spec = [&](const std::string& body) {
    writeText(dir() / "bad.yaml", "image: ok.png\n" + body);
    return (dir() / "bad.yaml").string();
  };
  EXPECT_EQ(itest::inputErrorField([&] {
              importHeightmap(spec("resolution: -1\norigin: [0, 0]\nheight_scale: 1\n"));
            }),
            "resolution");
  EXPECT_EQ(itest::inputErrorField([&] {
              importHeightmap(spec("resolution: .nan\norigin: [0, 0]\nheight_scale: 1\n"));
            }),
            "resolution");
  EXPECT_EQ(itest::inputErrorField(
                [&] { importHeightmap(spec("resolution: 0.02\norigin: [0]\nheight_scale: 1\n")); }),
            "origin");
  EXPECT_EQ(
      itest::inputErrorField([&] { importHeightmap(spec("resolution: 0.02\norigin: [0, 0]\n")); }),
      "height_scale");
  EXPECT_EQ(
      itest::inputErrorField([&] {
        importHeightmap(spec("resolution: 0.02\norigin: [0, 0]\nheight_scale: 1\nnodta: 3\n"));
      }),
      "nodta");
  // A resolution outside the map range (the scenario's [0.005, 0.2] m).
  EXPECT_EQ(itest::inputErrorField([&] {
              importHeightmap(spec("resolution: 0.5\norigin: [0, 0]\nheight_scale: 1\n"));
            }),
            "resolution");
  const std::string good = spec("resolution: 0.02\norigin: [0, 0]\nheight_scale: 1\n");
  EXPECT_NO_THROW(importHeightmap(good));
  EXPECT_EQ(itest::inputErrorField(
                [&] { importHeightmap(good, {.resolution = std::nan(""), .bounds = {}}); }),
            "resolution");
  EXPECT_EQ(itest::inputErrorField([&] {
              importHeightmap(good, {.resolution = {}, .bounds = Bounds{Vec2(1, 1), Vec2(0, 2)}});
            }),
            "bounds");

  // The image itself: truncated, not a PNG, colour, another bit depth.
  const std::string bytes = readTextFile((dir() / "ok.png").string());
  EXPECT_EQ(
      itest::inputErrorField([&] { decodeGrayPng(bytes.substr(0, bytes.size() / 2), "half.png"); }),
      "data");
  EXPECT_EQ(itest::inputErrorField([&] { decodeGrayPng("GIF89a........", "x.png"); }), "signature");
  {
    FILE* f = std::fopen((dir() / "rgb.png").c_str(), "wb");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_set_IHDR(png, info, 1, 1, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    unsigned char rgb[3] = {1, 2, 3};
    png_write_row(png, rgb);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
  }
  try {
    readGrayPng((dir() / "rgb.png").string());
    ADD_FAILURE() << "an RGB image was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "colour type");
    EXPECT_EQ(e.value(), "RGB");
    EXPECT_NE(std::string(e.what()).find("rgb.png"), std::string::npos);
  }
  // Headers claiming absurd dimensions (16 bytes of pixel data follow): refused before allocating.
  const auto headerOnly = [&](const char* name, png_uint_32 w, png_uint_32 h) {
    FILE* f = std::fopen((dir() / name).c_str(), "wb");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_set_IHDR(png, info, w, h, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    // One small IDAT chunk, so that the header is read completely (png_read_info stops there).
    const png_byte idat[5] = {'I', 'D', 'A', 'T', 0}, zeros[16] = {};
    png_write_chunk(png, idat, zeros, sizeof zeros);
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return (dir() / name).string();
  };
  EXPECT_EQ(itest::inputErrorField([&] { readGrayPng(headerOnly("huge.png", 100000, 100000)); }),
            "dimensions");
  EXPECT_EQ(itest::inputErrorField([&] { readGrayPng(headerOnly("big.png", 6000, 6000)); }), "png");
  itest::writeGrayPng(dir() / "eight.png", 2, 2, 8, {1, 2, 3, 4});
  writeText(dir() / "eight.yaml",
            "resolution: 0.1\norigin: [0, 0]\nheight_scale: 1\nnodata: 300\n");
  EXPECT_EQ(itest::inputErrorField([&] { importHeightmap((dir() / "eight.yaml").string()); }),
            "nodata");
  writeText(dir() / "missing.yaml",
            "image: nothere.png\nresolution: 0.1\norigin: [0, 0]\nheight_scale: 1\n");
  EXPECT_THROW(importHeightmap((dir() / "missing.yaml").string()), InputError);
}
