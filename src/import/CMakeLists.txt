# Terrain import: height-map images, GeoTIFF, point clouds and meshes into elevation maps.
wos_add_module(import
  SOURCES raster.cpp heightmap.cpp cloud_io.cpp cloud_fusion.cpp mesh.cpp geotiff.cpp
  DEPS wos::terrain wos::perception
  PRIVATE_DEPS fmt::fmt yaml-cpp PNG::PNG assimp::assimp GDAL::GDAL)
