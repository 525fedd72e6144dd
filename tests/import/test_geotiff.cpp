#include <gtest/gtest.h>

#include <cpl_conv.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <fstream>

#include "import_test_util.hpp"
#include "import_worlds.hpp"
#include "wos/core/error.hpp"
#include "wos/import/geotiff.hpp"
#include "wos_test_temp.hpp"

using namespace wos;
using namespace wos::importer;

namespace {

std::filesystem::path dir() {
  return wos::test::tempDir("import-geotiff");
}

// The UTM-like position of the stairs world and its altitude [m].
const Vec2 kOffset(500000.0, 4600000.0);
constexpr double kAltitude = 250.0;

// Writes a one-band UInt16 GeoTIFF: z = kAltitude + 0.01 v [m] (scale and offset on the band),
// nodata 65535, pixel size `pixel` [m], geotransform `gt` (default: north-up at kOffset), CRS
// `epsg` (0: none); the stairs world's heights, the corner x > 3.6, y < 0.4 nodata.
void writeStairsTiff(const std::filesystem::path& path, const double* gt = nullptr,
                     int epsg = 32632, bool georeferenced = true) {
  GDALAllRegister();
  const double pixel = 0.02;
  const int w = 200, h = 150;
  GDALDriverH drv = GDALGetDriverByName("GTiff");
  ASSERT_NE(drv, nullptr);
  GDALDatasetH ds = GDALCreate(drv, path.c_str(), w, h, 1, GDT_UInt16, nullptr);
  ASSERT_NE(ds, nullptr);
  double north[6] = {kOffset.x(), pixel, 0, kOffset.y() + h * pixel, 0, -pixel};
  if (georeferenced) GDALSetGeoTransform(ds, const_cast<double*>(gt ? gt : north));
  if (epsg) {
    OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
    OSRImportFromEPSG(srs, epsg);
    char* wkt = nullptr;
    OSRExportToWkt(srs, &wkt);
    GDALSetProjection(ds, wkt);
    CPLFree(wkt);
    OSRDestroySpatialReference(srs);
  }
  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  GDALSetRasterNoDataValue(band, 65535);
  GDALSetRasterScale(band, 0.01);
  GDALSetRasterOffset(band, kAltitude);
  const Scenario s = itest::stairsWorld();
  std::vector<std::uint16_t> px(static_cast<std::size_t>(w) * h);
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const Vec2 c((col + 0.5) * pixel, 3.0 - (row + 0.5) * pixel);
      px[static_cast<std::size_t>(row) * w + col] =
          c.x() > 3.6 && c.y() < 0.4
              ? 65535
              : static_cast<std::uint16_t>(std::lround(itest::patchHeightAt(s, c) / 0.01));
    }
  ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, w, h, px.data(), w, h, GDT_UInt16, 0, 0), CE_None);
  GDALClose(ds);
}

std::string errorField(const std::string& path) {
  return itest::inputErrorField([&] { importGeoTiff(path); });
}

}  // namespace

TEST(GeoTiff, StairsDemWithScaleOffsetAndNodataMatchesTheWorldAndIsPlanned) {
  const auto tif = dir() / "stairs.tif";
  writeStairsTiff(tif);
  const ElevationMap map = importGeoTiff(tif.string());
  Scenario s = itest::stairsWorld();
  const ElevationMap truth = buildElevationMap(s);
  ASSERT_EQ(map.cellsX(), truth.cellsX());
  ASSERT_EQ(map.cellsY(), truth.cellsY());
  EXPECT_NEAR((map.origin() - kOffset).norm(), 0.0, 1e-6);
  int unknown = 0;
  for (int ix = 0; ix < map.cellsX(); ++ix)
    for (int iy = 0; iy < map.cellsY(); ++iy) {
      const Vec2 c = truth.center({ix, iy});
      if (c.x() > 3.6 && c.y() < 0.4) {
        EXPECT_TRUE(ElevationMap::isUnknown(map.at({ix, iy})));
        ++unknown;
      } else {
        ASSERT_NEAR(map.at({ix, iy}), kAltitude + truth.at({ix, iy}), 1e-4) << ix << " " << iy;
      }
    }
  EXPECT_EQ(unknown, 400);
  // The same world where the DEM puts it.
  s.bounds = {s.bounds.min + kOffset, s.bounds.max + kOffset};
  s.startLeft.xy += kOffset;
  s.startRight.xy += kOffset;
  s.goal.center += kOffset;
  const auto plan = itest::planOn(s, map, 20000);
  ASSERT_TRUE(plan.has_value());
  EXPECT_TRUE(s.goal.contains(plan->footsteps.back().xy()));
  EXPECT_NEAR(plan->footsteps.back().position.z(), kAltitude, 1e-3);
}

TEST(GeoTiff, SouthUpRastersAreFlipped) {
  const double pixel = 0.02;
  const double south[6] = {0.0, pixel, 0, 0.0, 0, pixel};  // row 0 at y = 0 (the bottom)
  const auto tif = dir() / "south.tif";
  writeStairsTiff(tif, south);
  const ElevationMap m = importGeoTiff(tif.string());
  // Written as if north-up, so the picture is mirrored in y: the nodata corner (written in the
  // last rows) now lies at y > 2.6.
  EXPECT_TRUE(ElevationMap::isUnknown(m.elevation(Vec2(3.8, 2.8))));
  EXPECT_FALSE(ElevationMap::isUnknown(m.elevation(Vec2(3.8, 0.2))));
  EXPECT_NEAR(m.elevation(Vec2(2.2, 1.0)), kAltitude + 0.16, 1e-4);
}

TEST(GeoTiff, BadInputIsAnInputErrorNamingTheField) {
  const double rotated[6] = {0, 0.02, 0.001, 3, 0.001, -0.02};
  writeStairsTiff(dir() / "rotated.tif", rotated);
  EXPECT_EQ(errorField((dir() / "rotated.tif").string()), "geotransform");
  writeStairsTiff(dir() / "degrees.tif", nullptr, 4326);
  EXPECT_EQ(errorField((dir() / "degrees.tif").string()), "crs");
  writeStairsTiff(dir() / "plain.tif", nullptr, 0, false);
  EXPECT_EQ(errorField((dir() / "plain.tif").string()), "geotransform");
  std::ofstream(dir() / "junk.tif") << "II*\0 not really a tiff";
  EXPECT_EQ(errorField((dir() / "junk.tif").string()), "file");
  EXPECT_EQ(errorField((dir() / "absent.tif").string()), "");
}
