// Saving and loading elevation maps (map_io.hpp): a round trip keeps every value, the .npy files
// follow NumPy's format 1.0 byte for byte, and malformed files give errors naming file and field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include "wos/core/error.hpp"
#include "wos/terrain/map_io.hpp"
#include "wos_test_temp.hpp"

using namespace wos;

namespace {

ElevationMap sampleMap() {
  ElevationMap m(Bounds{Vec2(-0.4, 1.2), Vec2(0.6, 1.9)}, 0.02);
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = 0; iy < m.cellsY(); ++iy)
      m.set({ix, iy}, 0.001f * static_cast<float>(ix * 7 + iy));
  m.set({3, 4}, ElevationMap::kUnknown);
  m.set({0, 0}, ElevationMap::kHole);
  m.addLayer("variance", 0.25f).coeffRef(5, 6) = 1e-6f;
  return m;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void writeAll(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// The InputError's message, or "" if loading succeeds.
std::string loadError(const std::string& path) {
  try {
    loadElevationMap(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST(MapIo, RoundTripKeepsGeometryLayersUnknownAndHoles) {
  const ElevationMap m = sampleMap();
  const std::string path = test::tempFile("wos_test_map_io", "rt.json").string();
  saveElevationMap(m, path);
  const ElevationMap r = loadElevationMap(path);
  ASSERT_EQ(r.cellsX(), m.cellsX());
  ASSERT_EQ(r.cellsY(), m.cellsY());
  EXPECT_DOUBLE_EQ(r.resolution(), m.resolution());
  EXPECT_NEAR((r.origin() - m.origin()).norm(), 0.0, 1e-12);
  for (int ix = 0; ix < m.cellsX(); ++ix)
    for (int iy = 0; iy < m.cellsY(); ++iy) {
      const float a = m.at({ix, iy}), b = r.at({ix, iy});
      if (std::isnan(a))
        EXPECT_TRUE(std::isnan(b));
      else
        EXPECT_EQ(a, b) << ix << "," << iy;
    }
  EXPECT_TRUE(ElevationMap::isHole(r.at({0, 0})));
  EXPECT_TRUE(ElevationMap::isUnknown(r.at({3, 4})));
  ASSERT_TRUE(r.hasLayer("variance"));
  EXPECT_EQ(r.layer("variance")(5, 6), 1e-6f);
  EXPECT_EQ(r.layer("variance")(0, 0), 0.25f);
}

TEST(MapIo, NpyFilesFollowTheNumpyFormat) {
  const ElevationMap m = sampleMap();
  const auto dir = test::tempDir("wos_test_map_io");
  saveElevationMap(m, (dir / "fmt.json").string());
  const std::string npy = readAll((dir / "fmt.elevation.npy").string());
  ASSERT_GT(npy.size(), 10u);
  EXPECT_EQ(npy.substr(0, 6), "\x93NUMPY");
  EXPECT_EQ(npy[6], '\x01');
  EXPECT_EQ(npy[7], '\x00');
  const std::size_t len = static_cast<unsigned char>(npy[8]) |
                          (static_cast<std::size_t>(static_cast<unsigned char>(npy[9])) << 8);
  EXPECT_EQ((10 + len) % 64, 0u);  // the data is 64-byte aligned
  const std::string dict = npy.substr(10, len);
  EXPECT_EQ(dict.back(), '\n');
  EXPECT_NE(dict.find("'descr': '<f4'"), std::string::npos);
  EXPECT_NE(dict.find("'shape': (" + std::to_string(m.cellsX()) + ", " +
                      std::to_string(m.cellsY()) + ")"),
            std::string::npos);
  ASSERT_EQ(npy.size(), 10 + len + sizeof(float) * m.cellsX() * m.cellsY());
  // C order: element [ix, iy] at offset (ix * ny + iy).
  float v = 0;
  std::memcpy(&v, npy.data() + 10 + len + sizeof(float) * (2 * m.cellsY() + 5), sizeof v);
  EXPECT_EQ(v, m.at({2, 5}));
  const std::string header = readAll((dir / "fmt.json").string());
  EXPECT_NE(header.find("\"format\": \"wos-elevation-map\""), std::string::npos);
  EXPECT_NE(header.find("fmt.variance.npy"), std::string::npos);
}

TEST(MapIo, MalformedFilesNameTheFileAndField) {
  const ElevationMap m = sampleMap();
  const auto dir = test::tempDir("wos_test_map_io");
  const std::string path = (dir / "bad.json").string();
  saveElevationMap(m, path);
  const std::string good = readAll(path);
  const auto withHeader = [&](const std::string& from, const std::string& to) {
    std::string h = good;
    const auto at = h.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    h.replace(at, from.size(), to);
    writeAll(path, h);
    return loadError(path);
  };
  std::string e = withHeader("\"resolution\": 0.02", "\"resolution\": -1");
  EXPECT_NE(e.find("bad.json"), std::string::npos) << e;
  EXPECT_NE(e.find("resolution"), std::string::npos) << e;
  e = withHeader("\"format\": \"wos-elevation-map\"", "\"format\": \"other\"");
  EXPECT_NE(e.find("format"), std::string::npos) << e;
  e = withHeader("\"cells\": [\n    " + std::to_string(m.cellsX()),
                 "\"cells\": [\n    " + std::to_string(m.cellsX() + 1));
  EXPECT_NE(e.find("bad.elevation.npy"), std::string::npos) << e;
  EXPECT_NE(e.find("too small for the header's cells"), std::string::npos) << e;
  writeAll(path, "{ not json");
  e = loadError(path);
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
  // A truncated layer file.
  writeAll(path, good);
  const std::string npy = readAll((dir / "bad.elevation.npy").string());
  writeAll((dir / "bad.elevation.npy").string(), npy.substr(0, npy.size() - 10));
  e = loadError(path);
  EXPECT_NE(e.find("size does not match its header"), std::string::npos) << e;
  EXPECT_NE(loadError((dir / "missing.json").string()).find("cannot open"), std::string::npos);
}
