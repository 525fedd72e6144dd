#pragma once
/// @file import_worlds.hpp
/// The imported test worlds of docs/terrain.md "Importing terrain", written as the files a user
/// would import: a staircase height map (16-bit PNG + sidecar YAML), a PLY cloud of the same
/// staircase made by the project's depth camera model with noise, and an STL of the Spacious
/// scenario. Each writer returns the path to pass to `wos import`; the matching Scenario gives the
/// start stance and goal (tests plan on the imported map with PlanningProblem::fromScenario).

#include <png.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "wos/perception/depth_camera.hpp"
#include "wos/perception/heightfield_raycast.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::itest {

/// A 4 x 3 m floor at z = 0 with a staircase across it (0.08 m up at x = 1.6, 0.16 m at 2.0, back
/// to 0.08 m at 2.4 and to the floor at 2.8; 0.4 m treads) and a 1.2 m wall block; start at
/// x = 0.5 facing +x, goal of radius 0.5 m at (3.4, 1.5).
inline Scenario stairsWorld() {
  Scenario s;
  s.name = "imported stairs";
  s.bounds = {Vec2(0, 0), Vec2(4, 3)};
  s.patches.push_back({Vec2(2.0, 1.5), Vec2(4.0, 3.0), 0.0, 0.0, "floor"});
  s.patches.push_back({Vec2(1.8, 1.5), Vec2(0.4, 3.0), 0.0, 0.08, "step 1"});
  s.patches.push_back({Vec2(2.2, 1.5), Vec2(0.4, 3.0), 0.0, 0.16, "step 2"});
  s.patches.push_back({Vec2(2.6, 1.5), Vec2(0.4, 3.0), 0.0, 0.08, "step 3"});
  s.patches.push_back({Vec2(1.0, 2.55), Vec2(0.3, 0.9), 0.0, 1.2, "wall"});
  s.startLeft = {Vec2(0.5, 1.6), 0.0};
  s.startRight = {Vec2(0.5, 1.4), 0.0};
  s.startSwing = Foot::Right;
  s.goal = {Vec2(3.4, 1.5), 0.5};
  return s;
}

/// Writes an 8- or 16-bit grayscale PNG with libpng (row 0 first); throws on failure.
inline void writeGrayPng(const std::filesystem::path& path, int width, int height, int bitDepth,
                         const std::vector<std::uint16_t>& pixels) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path.string());
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::vector<unsigned char> row(static_cast<std::size_t>(width) * (bitDepth / 8));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    throw std::runtime_error("libpng failed on " + path.string());
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, width, height, bitDepth, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::uint16_t v = pixels[static_cast<std::size_t>(y) * width + x];
      if (bitDepth == 8) {
        row[x] = static_cast<unsigned char>(v);
      } else {
        row[2 * x] = static_cast<unsigned char>(v >> 8);
        row[2 * x + 1] = static_cast<unsigned char>(v & 0xff);
      }
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

/// The height of the highest patch of `s` whose section contains p, else the ground, else -inf
/// (an independent point-sampling of the patches, not buildElevationMap).
inline double patchHeightAt(const Scenario& s, const Vec2& p) {
  double best = -INFINITY;
  bool any = false;
  for (const Patch& patch : s.patches)
    if (patch.section().contains(p)) {
      best = std::max(best, patch.height);
      any = true;
    }
  return any ? best : (s.ground ? *s.ground : -INFINITY);
}

/// Renders the world's patches into a 16-bit height map of `pixel` [m/px] (each pixel the patch
/// height at its centre; 0.1 mm per grey level; grey level 65535 = nodata) with its sidecar YAML
/// `stem`.yaml beside `stem`.png; pixels whose centre lies in `unknown` get nodata. Returns the
/// YAML's path.
inline std::filesystem::path writeStairsHeightmap(
    const std::filesystem::path& dir, const std::string& stem = "stairs", double pixel = 0.02,
    const Bounds& unknown = {Vec2(3.6, 0.0), Vec2(4.0, 0.4)}) {
  const Scenario s = stairsWorld();
  const int w = static_cast<int>(std::lround(4.0 / pixel)),
            h = static_cast<int>(std::lround(3.0 / pixel));
  std::vector<std::uint16_t> px(static_cast<std::size_t>(w) * h);
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const Vec2 c((col + 0.5) * pixel, 3.0 - (row + 0.5) * pixel);  // row 0 = max y
      px[static_cast<std::size_t>(row) * w + col] =
          unknown.contains(c) ? 65535
                              : static_cast<std::uint16_t>(std::lround(patchHeightAt(s, c) / 1e-4));
    }
  writeGrayPng(dir / (stem + ".png"), w, h, 16, px);
  std::ofstream(dir / (stem + ".yaml"))
      << "# A staircase height map written by tests/import/import_worlds.hpp\n"
      << "image: " << stem << ".png\nresolution: " << pixel
      << "\norigin: [0, 0]\nheight_scale: 0.0001\nheight_offset: 0\nnodata: 65535\n";
  return dir / (stem + ".yaml");
}

/// PLY encodings writePly can produce.
enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

/// Writes points as a PLY file with float x y z and, to exercise skipping, an extra uchar
/// property "intensity" before z and a face element after the vertices.
inline void writePly(const std::filesystem::path& path, const std::vector<Eigen::Vector3f>& pts,
                     PlyFormat format) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat "
      << (format == PlyFormat::Ascii                ? "ascii"
          : format == PlyFormat::BinaryLittleEndian ? "binary_little_endian"
                                                    : "binary_big_endian")
      << " 1.0\ncomment written by tests/import/import_worlds.hpp\nelement vertex " << pts.size()
      << "\nproperty float x\nproperty float y\nproperty uchar intensity\nproperty float z\n"
      << "element face 0\nproperty list uchar int vertex_indices\nend_header\n";
  const auto put = [&](float v) {
    unsigned char b[4];
    std::memcpy(b, &v, 4);
    if (format == PlyFormat::BinaryBigEndian) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
    out.write(reinterpret_cast<const char*>(b), 4);
  };
  for (const auto& p : pts) {
    if (format == PlyFormat::Ascii) {
      char line[96];
      std::snprintf(line, sizeof line, "%.9g %.9g 7 %.9g\n", p.x(), p.y(), p.z());
      out << line;
    } else {
      put(p.x());
      put(p.y());
      out.put(7);
      put(p.z());
    }
  }
}

/// The camera poses of stairsCloud(), a survey of the stairs from both ends (a down step hides
/// the ground just behind it from a camera on the near side): 1.4 m high, pitched down 0.7 rad;
/// `frames` poses walking from x = -0.6 m towards the stairs in 0.1 m steps, then as many from
/// x = 4.6 m back towards them (yaw pi), the head swaying (y 1.5 +- 0.5 m, yaw +- 0.35 rad).
inline std::vector<perception::CameraPose> stairsCameraPoses(int frames = 8) {
  std::vector<perception::CameraPose> poses;
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < frames; ++k) {
      const double x = side == 0 ? -0.6 + 0.1 * k : 4.6 - 0.1 * k;
      const double yaw = (side == 0 ? 0.0 : M_PI) + 0.35 * std::sin(0.7 * k + 0.5);
      poses.push_back(
          perception::lookingPose(Vec3(x, 1.5 + 0.5 * std::sin(1.3 * k), 1.4), yaw, 0.7));
    }
  return poses;
}

/// The stairs world seen by the project's depth camera model from stairsCameraPoses():
/// perception::renderDepth of the true map with the default structured-light noise (fixed seed),
/// then depthToPointCloud; all frames' points together.
inline std::vector<Eigen::Vector3f> stairsCloud(int frames = 8, std::uint64_t seed = 7) {
  const ElevationMap truth = buildElevationMap(stairsWorld());
  const auto K = perception::CameraIntrinsics::fromVerticalFov(160, 120, 0.785);
  const perception::StructuredLightNoise noise;
  std::mt19937_64 rng(seed);
  perception::DepthImage img;
  perception::PointCloud cloud;
  std::vector<Eigen::Vector3f> all;
  for (const auto& pose : stairsCameraPoses(frames)) {
    perception::renderDepth(truth, K, pose, img, &noise, &rng);
    perception::depthToPointCloud(img, K, pose, noise, cloud);
    all.insert(all.end(), cloud.points.begin(), cloud.points.end());
  }
  return all;
}

/// Writes stairsCloud() as a binary little-endian PLY `name` in `dir`; returns its path.
inline std::filesystem::path writeStairsPly(const std::filesystem::path& dir,
                                            const std::string& name = "stairs-cloud.ply") {
  writePly(dir / name, stairsCloud(), PlyFormat::BinaryLittleEndian);
  return dir / name;
}

/// A triangle of a mesh [m].
struct Triangle {
  Eigen::Vector3f a, b, c;  ///< corners, counter-clockwise seen from outside
};

/// The 12 triangles of the closed box over the rectangle `r` from z0 to z1 [m].
inline void addBox(std::vector<Triangle>& out, const OrientedRect& r, double z0, double z1) {
  const auto c = r.corners();
  const auto v = [&](int i, double z) {
    return Eigen::Vector3f(static_cast<float>(c[i].x()), static_cast<float>(c[i].y()),
                           static_cast<float>(z));
  };
  out.push_back({v(0, z1), v(1, z1), v(2, z1)});  // top
  out.push_back({v(0, z1), v(2, z1), v(3, z1)});
  out.push_back({v(0, z0), v(2, z0), v(1, z0)});  // bottom
  out.push_back({v(0, z0), v(3, z0), v(2, z0)});
  for (int i = 0; i < 4; ++i) {  // sides
    const int j = (i + 1) % 4;
    out.push_back({v(i, z0), v(j, z0), v(j, z1)});
    out.push_back({v(i, z0), v(j, z1), v(i, z1)});
  }
}

/// The scenario's world as closed boxes: the ground (if any) a 0.1 m slab under the bounds, each
/// patch a box from 0.1 m below the lowest level up to its top.
inline std::vector<Triangle> scenarioTriangles(const Scenario& s) {
  std::vector<Triangle> t;
  double low = s.ground.value_or(0.0);
  for (const Patch& p : s.patches) low = std::min(low, p.height);
  low -= 0.1;
  if (s.ground) {
    const Vec2 c = 0.5 * (s.bounds.min + s.bounds.max), d = s.bounds.max - s.bounds.min;
    addBox(t, OrientedRect{c, 0.0, d.x(), d.y()}, low, *s.ground);
  }
  for (const Patch& p : s.patches) addBox(t, p.section(), low, p.height);
  return t;
}

/// Writes triangles as an STL file, binary or ASCII.
inline void writeStl(const std::filesystem::path& path, const std::vector<Triangle>& tris,
                     bool binary) {
  std::ofstream out(path, std::ios::binary);
  const auto normal = [](const Triangle& t) {
    Eigen::Vector3f n = (t.b - t.a).cross(t.c - t.a);
    return n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f(0, 0, 1);
  };
  if (!binary) {
    out << "solid wos\n";
    char buf[128];
    for (const Triangle& t : tris) {
      const Eigen::Vector3f n = normal(t);
      std::snprintf(buf, sizeof buf, "facet normal %g %g %g\n outer loop\n", n.x(), n.y(), n.z());
      out << buf;
      for (const auto* p : {&t.a, &t.b, &t.c}) {
        std::snprintf(buf, sizeof buf, "  vertex %.9g %.9g %.9g\n", p->x(), p->y(), p->z());
        out << buf;
      }
      out << " endloop\nendfacet\n";
    }
    out << "endsolid wos\n";
    return;
  }
  char header[80] = "binary STL written by tests/import/import_worlds.hpp";
  out.write(header, 80);
  const std::uint32_t n = static_cast<std::uint32_t>(tris.size());
  out.write(reinterpret_cast<const char*>(&n), 4);  // little-endian hosts only (x86, arm)
  for (const Triangle& t : tris) {
    const Eigen::Vector3f nn = normal(t);
    for (const auto* p : {&nn, &t.a, &t.b, &t.c})
      out.write(reinterpret_cast<const char*>(p->data()), 12);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

/// Writes the Spacious scenario (data/scenarios/spacious.yaml, at `scenarioPath`) as a binary
/// STL `name` in `dir`; returns its path.
inline std::filesystem::path writeSpaciousStl(const std::filesystem::path& dir,
                                              const std::string& scenarioPath,
                                              const std::string& name = "spacious.stl") {
  writeStl(dir / name, scenarioTriangles(loadScenario(scenarioPath)), true);
  return dir / name;
}

}  // namespace wos::itest
