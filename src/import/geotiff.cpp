#include "wos/import/geotiff.hpp"

#include <cpl_error.h>
#include <fmt/format.h>
#include <gdal.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <filesystem>
#include <mutex>
#include <vector>

#include "wos/core/error.hpp"

namespace wos::importer {

namespace {

// Closes a GDAL dataset when it goes out of scope.
struct Dataset {
  GDALDatasetH h = nullptr;
  ~Dataset() {
    if (h) GDALClose(h);
  }
};

std::string lastGdalMessage() {
  const char* m = CPLGetLastErrorMsg();
  return m && *m ? m : "GDAL cannot open it";
}

}  // namespace

HeightRaster readGeoTiff(const std::string& path) {
  static std::once_flag registered;
  std::call_once(registered, [] { GDALAllRegister(); });
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "", "no such file (or not a regular file)");
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  Dataset ds;
  ds.h = GDALOpen(path.c_str(), GA_ReadOnly);
  CPLPopErrorHandler();
  if (!ds.h) throw InputError(path, "file", "not a raster GDAL reads", lastGdalMessage());
  double gt[6] = {0, 1, 0, 0, 0, 1};
  if (GDALGetGeoTransform(ds.h, gt) != CE_None)
    throw InputError(path, "geotransform", "missing (the raster is not georeferenced)");
  if (gt[2] != 0 || gt[4] != 0)
    throw InputError(
        path, "geotransform", "rotated or sheared rasters are not supported",
        fmt::format("[{}, {}, {}, {}, {}, {}]", gt[0], gt[1], gt[2], gt[3], gt[4], gt[5]));
  if (!(gt[1] > 0 && std::isfinite(gt[1]) && gt[5] != 0 && std::isfinite(gt[5]) &&
        std::isfinite(gt[0]) && std::isfinite(gt[3])))
    throw InputError(path, "geotransform", "expected a positive pixel width and a non-zero height",
                     fmt::format("{} x {}", gt[1], gt[5]));
  if (const char* wkt = GDALGetProjectionRef(ds.h); wkt && *wkt) {
    OGRSpatialReferenceH srs = OSRNewSpatialReference(wkt);
    const bool geographic = srs && OSRIsGeographic(srs);
    if (srs) OSRDestroySpatialReference(srs);
    if (geographic)
      throw InputError(path, "crs",
                       "geographic coordinates (degrees); reproject to a metric CRS first, e.g. "
                       "gdalwarp -t_srs EPSG:32632",
                       "geographic");
  }
  const int w = GDALGetRasterXSize(ds.h), h = GDALGetRasterYSize(ds.h);
  if (w <= 0 || h <= 0 || static_cast<double>(w) * h > ElevationMap::kMaxCells)
    throw InputError(path, "dimensions", "expected 1 to 40 million pixels",
                     fmt::format("{} x {}", w, h));
  if (GDALGetRasterCount(ds.h) < 1) throw InputError(path, "band", "the raster has no band");
  GDALRasterBandH band = GDALGetRasterBand(ds.h, 1);
  int hasNodata = 0, hasScale = 0, hasOffset = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &hasNodata);
  double scale = GDALGetRasterScale(band, &hasScale),
         offset = GDALGetRasterOffset(band, &hasOffset);
  if (!hasScale) scale = 1.0;
  if (!hasOffset) offset = 0.0;
  if (!std::isfinite(scale) || scale == 0 || !std::isfinite(offset))
    throw InputError(path, "band 1 scale/offset", "must be finite, scale non-zero",
                     fmt::format("{} / {}", scale, offset));
  std::vector<double> raw(static_cast<std::size_t>(w) * h);
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const CPLErr err = GDALRasterIO(band, GF_Read, 0, 0, w, h, raw.data(), w, h, GDT_Float64, 0, 0);
  CPLPopErrorHandler();
  if (err != CE_None) throw InputError(path, "band 1", "cannot read the pixels", lastGdalMessage());

  HeightRaster r;
  r.width = w;
  r.height = h;
  r.pixelX = gt[1];
  r.pixelY = std::abs(gt[5]);
  // Pixel (0, 0)'s corner is (gt[0], gt[3]); north-up rasters (gt[5] < 0) start at the top.
  const bool northUp = gt[5] < 0;
  r.origin = Vec2(gt[0], northUp ? gt[3] + h * gt[5] : gt[3]);
  r.values.resize(raw.size());
  for (int row = 0; row < h; ++row) {
    const int src = northUp ? row : h - 1 - row;  // south-up rasters: flip to row 0 = max y
    for (int col = 0; col < w; ++col) {
      const double v = raw[static_cast<std::size_t>(src) * w + col];
      const bool missing =
          std::isnan(v) || (hasNodata && (v == nodata || (std::isnan(nodata) && std::isnan(v))));
      const double z = offset + scale * v;
      r.values[static_cast<std::size_t>(row) * w + col] =
          missing || !std::isfinite(z) ? ElevationMap::kUnknown : static_cast<float>(z);
    }
  }
  return r;
}

ElevationMap importGeoTiff(const std::string& path, const MapGeometry& geometry) {
  return rasterToMap(readGeoTiff(path), geometry, path);
}

}  // namespace wos::importer
