#pragma once
/// @file geotiff.hpp
/// GeoTIFF digital elevation models (read with GDAL): band 1 of a north-up raster (a geotransform
/// without rotation terms) in a projected, metric coordinate system; the map's x, y are the
/// raster's coordinates [m]. The band's nodata value becomes unknown; its scale and offset are
/// applied (z = offset + scale * value [m]).

#include <string>

#include "wos/import/raster.hpp"

namespace wos::importer {

/// Reads band 1 of a GeoTIFF (or any raster GDAL reads) as a HeightRaster. A missing or rotated
/// geotransform, geographic (degree) coordinates, absurd dimensions or an unreadable file ->
/// InputError naming the file and the field (geotransform, crs, dimensions, band).
HeightRaster readGeoTiff(const std::string& path);

/// readGeoTiff, then rasterToMap (each cell the maximum of the pixels it overlaps).
ElevationMap importGeoTiff(const std::string& path, const MapGeometry& geometry = {});

}  // namespace wos::importer
