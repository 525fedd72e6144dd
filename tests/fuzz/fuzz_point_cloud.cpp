// libFuzzer target: the readers of `wos import` that parse bytes themselves. The first byte picks
// the reader of the rest of the input: 0 PLY (parsePly), 1 PCD (parsePcd), 2 PNG (decodeGrayPng,
// then toRaster and rasterToMap of the image at 0.02 m per pixel). Bad input may only ever be an
// InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "wos/core/error.hpp"
#include "wos/import/heightmap.hpp"
#include "wos/import/point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 3) {
      case 0:
        (void)wos::importer::parsePly(rest, "fuzz.ply");
        break;
      case 1:
        (void)wos::importer::parsePcd(rest, "fuzz.pcd");
        break;
      default: {
        const wos::importer::GrayImage img = wos::importer::decodeGrayPng(rest, "fuzz.png");
        wos::importer::HeightmapSpec spec;
        spec.resolution = 0.02;
        spec.heightScale = 0.001;
        spec.nodata = 0;
        (void)wos::importer::rasterToMap(wos::importer::toRaster(img, spec), {}, "fuzz.png");
      }
    }
  } catch (const wos::InputError&) {
  }
  return 0;
}
