#pragma once
/// @file map_io.hpp
/// Saving and loading an ElevationMap, every layer included, so that a map built on-line can be
/// inspected or planned on again. The format (docs/terrain.md "Map files"):
/// - NAME.json: {"format": "wos-elevation-map", "version": 1, "resolution": r [m],
///   "origin": [x0, y0] [m], "cells": [nx, ny], "layers": {"elevation": "NAME.elevation.npy",
///   ...}};
/// - one NumPy .npy file per layer (little-endian float32, C order, shape (nx, ny): index [ix, iy]
///   as in ElevationMap), readable with numpy.load. Unknown cells are NaN, holes -inf.

#include <string>

#include "wos/terrain/elevation_map.hpp"

namespace wos {

/// Writes `map` as `path` (the JSON header, ending in .json) and one .npy file per layer beside
/// it. Throws std::runtime_error naming the file if it cannot be written.
void saveElevationMap(const ElevationMap& map, const std::string& path);

/// Reads a map written by saveElevationMap. Throws InputError naming the file and field for a
/// malformed header or layer file (wrong shape, dtype, truncated data).
ElevationMap loadElevationMap(const std::string& path);

}  // namespace wos
