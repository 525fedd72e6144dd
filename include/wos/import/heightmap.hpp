#pragma once
/// @file heightmap.hpp
/// Height-map images: an 8- or 16-bit grayscale PNG whose geometry and height scale are given
/// in a sidecar YAML file (format in docs/terrain.md "Importing terrain"):
/// @code
///   image: stairs.png      # optional; default: the YAML file's name with .png
///   resolution: 0.02       # pixel side [m/px]
///   origin: [0, 0]         # world position of the image's lower-left corner [m]
///   height_scale: 0.001    # [m per grey level]: z = height_offset + height_scale * value
///   height_offset: 0       # [m] (default 0)
///   nodata: 65535          # optional grey level -> unknown cell
///   hole: 0                # optional grey level -> hole (no ground)
/// @endcode
/// Image row 0 is the maximum y (north up, as in GIS), column 0 the minimum x.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wos/import/raster.hpp"

namespace wos::importer {

/// The sidecar description of a height-map image.
struct HeightmapSpec {
  std::string image;           ///< path of the PNG (resolved against the YAML's folder)
  double resolution = 0.0;     ///< pixel side [m/px]
  Vec2 origin = Vec2::Zero();  ///< lower-left corner of the image in the world [m]
  double heightScale = 1.0;    ///< [m per grey level]
  double heightOffset = 0.0;   ///< [m]
  std::optional<long> nodata;  ///< grey level of unknown pixels
  std::optional<long> hole;    ///< grey level of hole pixels
};

/// A decoded grayscale image.
struct GrayImage {
  int width = 0;                      ///< [px]
  int height = 0;                     ///< [px]
  int bitDepth = 0;                   ///< 8 or 16
  std::vector<std::uint16_t> pixels;  ///< row-major grey levels, row 0 (the top) first
};

/// Reads a sidecar YAML; every problem is an InputError naming the file, field and value.
HeightmapSpec loadHeightmapSpec(const std::string& yamlPath);

/// Decodes an 8- or 16-bit grayscale PNG (no alpha) held in memory; `source` names it in errors.
/// A colour or palette image, another bit depth, absurd dimensions, a truncated or corrupt
/// stream -> InputError(source, field, problem, value).
GrayImage decodeGrayPng(const std::string& bytes, const std::string& source);
/// Reads and decodes a PNG file (decodeGrayPng).
GrayImage readGrayPng(const std::string& path);

/// The heights of an image under a spec (nodata -> NaN, hole -> -inf, else offset + scale v).
HeightRaster toRaster(const GrayImage& image, const HeightmapSpec& spec);

/// Imports a height map described by the sidecar `yamlPath` into an ElevationMap (rasterToMap:
/// each cell the maximum of the pixels it overlaps).
ElevationMap importHeightmap(const std::string& yamlPath, const MapGeometry& geometry = {});

}  // namespace wos::importer
