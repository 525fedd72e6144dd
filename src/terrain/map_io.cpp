#include "wos/terrain/map_io.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "wos/core/error.hpp"
#include "wos/core/json_file.hpp"
#include "wos/core/output_file.hpp"

namespace wos {
namespace {

static_assert(std::endian::native == std::endian::little, "the .npy writer assumes little-endian");

constexpr const char* kFormat = "wos-elevation-map";

// NPY format 1.0: magic, version, a little-endian uint16 header length, then a Python dict
// literal padded with spaces and ended by '\n' so that the data starts at a multiple of 64.
void writeNpy(const Eigen::MatrixXf& m, const std::string& path) {
  std::string header = fmt::format(
      "{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}), }}", m.rows(), m.cols());
  const std::size_t unpadded = 10 + header.size() + 1;
  header.append((64 - unpadded % 64) % 64, ' ');
  header.push_back('\n');
  OutputFile file(path, "map layer");
  std::ostream& out = file.stream();
  out.write("\x93NUMPY\x01\x00", 8);
  const auto len = static_cast<std::uint16_t>(header.size());
  const char lenBytes[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
  out.write(lenBytes, 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  // C order, shape (rows, cols): row ix holds the cells (ix, 0..ny-1).
  std::vector<float> row(static_cast<std::size_t>(m.cols()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) row[static_cast<std::size_t>(j)] = m(i, j);
    out.write(reinterpret_cast<const char*>(row.data()),
              static_cast<std::streamsize>(row.size() * sizeof(float)));
  }
  file.commit();
}

// The header dict of a .npy file, e.g. {'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }
// parsed as the format defines it (a Python literal of exactly these three keys), not searched
// for substrings.
struct NpyHeader {
  std::string descr;
  bool fortranOrder = false;
  std::vector<long long> shape;
};

NpyHeader parseNpyHeader(const std::string& text, const std::string& path) {
  std::size_t i = 0;
  const auto bad = [&](const std::string& what) -> InputError {
    std::string shown = text;
    while (!shown.empty() && (shown.back() == ' ' || shown.back() == '\n')) shown.pop_back();
    return InputError(path, "header", "malformed .npy header: " + what, shown);
  };
  const auto skip = [&] {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\n')) ++i;
  };
  const auto expect = [&](char c) {
    skip();
    if (i >= text.size() || text[i] != c) throw bad(std::string("expected '") + c + "'");
    ++i;
  };
  const auto quoted = [&] {
    skip();
    if (i >= text.size() || (text[i] != '\'' && text[i] != '"')) throw bad("expected a string");
    const char q = text[i++];
    const std::size_t end = text.find(q, i);
    if (end == std::string::npos) throw bad("unterminated string");
    std::string v = text.substr(i, end - i);
    i = end + 1;
    return v;
  };
  NpyHeader h;
  std::set<std::string> keys;
  expect('{');
  for (;;) {
    skip();
    if (i < text.size() && text[i] == '}') break;
    const std::string key = quoted();
    expect(':');
    skip();
    if (!keys.insert(key).second) throw bad("key '" + key + "' twice");
    if (key == "descr") {
      h.descr = quoted();
    } else if (key == "fortran_order") {
      if (text.compare(i, 4, "True") == 0) {
        h.fortranOrder = true;
        i += 4;
      } else if (text.compare(i, 5, "False") == 0) {
        i += 5;
      } else {
        throw bad("fortran_order must be True or False");
      }
    } else if (key == "shape") {
      expect('(');
      for (;;) {
        skip();
        if (i < text.size() && text[i] == ')') break;
        std::size_t used = 0;
        long long v = 0;
        try {
          v = std::stoll(text.substr(i, 20), &used);
        } catch (const std::exception&) {
          throw bad("shape must be a tuple of integers");
        }
        if (v < 0) throw bad("negative shape");
        h.shape.push_back(v);
        i += used;
        skip();
        if (i < text.size() && text[i] == ',') ++i;
      }
      ++i;
    } else {
      throw bad("unknown key '" + key + "'");
    }
    skip();
    if (i < text.size() && text[i] == ',') ++i;
  }
  ++i;
  skip();
  if (i != text.size()) throw bad("text after the dict");
  if (keys.size() != 3) throw bad("needs descr, fortran_order and shape");
  return h;
}

Eigen::MatrixXf readNpy(const std::string& path, const std::string& header, int nx, int ny) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the layer file");
  char magic[10];
  in.read(magic, 10);
  if (!in || std::memcmp(magic, "\x93NUMPY", 6) != 0 || magic[6] != 1)
    throw InputError(path, "", "not a version 1 .npy file");
  const std::size_t len = static_cast<unsigned char>(magic[8]) |
                          (static_cast<std::size_t>(static_cast<unsigned char>(magic[9])) << 8);
  std::string dict(len, '\0');
  in.read(dict.data(), static_cast<std::streamsize>(len));
  if (!in) throw InputError(path, "", "truncated .npy header");
  const NpyHeader h = parseNpyHeader(dict, path);
  if (h.descr != "<f4")
    throw InputError(path, "descr", "the layer must be little-endian float32 ('<f4')", h.descr);
  if (h.fortranOrder) throw InputError(path, "fortran_order", "the layer must be in C order");
  if (h.shape.size() != 2 || h.shape[0] != nx || h.shape[1] != ny)
    throw InputError(path, "shape", "does not match the header " + header + "'s cells",
                     fmt::format("expected ({}, {})", nx, ny));
  // Exactly the data: no bytes missing, none after.
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  const auto expected = 10 + len + static_cast<std::uintmax_t>(nx) * ny * sizeof(float);
  if (ec || size != expected)
    throw InputError(path, "", "the layer file's size does not match its header",
                     fmt::format("{} bytes, expected {}", ec ? 0 : size, expected));
  Eigen::MatrixXf m(nx, ny);
  std::vector<float> row(static_cast<std::size_t>(ny));
  for (int i = 0; i < nx; ++i) {
    in.read(reinterpret_cast<char*>(row.data()),
            static_cast<std::streamsize>(row.size() * sizeof(float)));
    if (!in) throw InputError(path, "", "truncated layer data", fmt::format("row {} of {}", i, nx));
    for (int j = 0; j < ny; ++j) m(i, j) = row[static_cast<std::size_t>(j)];
  }
  return m;
}

// A layer file named in map.json: a plain file name in the map's own folder (no folder part, no
// "..", not absolute), so a map cannot make wos read files elsewhere.
std::string layerPath(const std::filesystem::path& dir, const std::string& mapPath,
                      const std::string& layer, const std::string& file) {
  const std::filesystem::path f(file);
  if (file.empty() || f.has_parent_path() || f.is_absolute() || file == "." || file == ".." ||
      file.find('/') != std::string::npos || file.find('\\') != std::string::npos)
    throw InputError(mapPath, "layers." + layer, "must be a plain file name in the map's folder",
                     "\"" + file + "\"");
  return (dir / f).string();
}

std::string layerFileName(const std::filesystem::path& header, const std::string& layer) {
  return header.stem().string() + "." + layer + ".npy";
}

}  // namespace

void saveElevationMap(const ElevationMap& map, const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path header(path);
  const fs::path dir = header.parent_path();
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["resolution"] = map.resolution();
  j["origin"] = {map.origin().x(), map.origin().y()};
  j["cells"] = {map.cellsX(), map.cellsY()};
  std::vector<std::string> names{ElevationMap::kElevation};
  for (const std::string& n : map.layerNames()) names.push_back(n);
  for (const std::string& n : names) {
    const std::string file = layerFileName(header, n);
    writeNpy(n == ElevationMap::kElevation ? map.elevationLayer() : map.layer(n),
             (dir / file).string());
    j["layers"][n] = file;
  }
  writeTextFile(path, j.dump(2) + "\n", "map");
}

ElevationMap loadElevationMap(const std::string& path) {
  namespace fs = std::filesystem;
  const nlohmann::json j = readJsonFile(path);
  const auto field = [&](const char* name) -> const nlohmann::json& {
    if (!j.is_object() || !j.contains(name)) throw InputError(path, name, "missing");
    return j[name];
  };
  if (field("format") != kFormat)
    throw InputError(path, "format", std::string("must be \"") + kFormat + "\"",
                     field("format").dump());
  if (field("version") != 1)
    throw InputError(path, "version", "unsupported version", field("version").dump());
  const nlohmann::json& r = field("resolution");
  if (!r.is_number() || !(r.get<double>() > 0) || !std::isfinite(r.get<double>()))
    throw InputError(path, "resolution", "must be a positive number [m]", r.dump());
  const nlohmann::json& o = field("origin");
  if (!o.is_array() || o.size() != 2 || !o[0].is_number() || !o[1].is_number() ||
      !std::isfinite(o[0].get<double>()) || !std::isfinite(o[1].get<double>()))
    throw InputError(path, "origin", "must be [x0, y0] in metres", o.dump());
  const nlohmann::json& c = field("cells");
  if (!c.is_array() || c.size() != 2 || !c[0].is_number_integer() || !c[1].is_number_integer() ||
      c[0].get<long long>() < 1 || c[1].get<long long>() < 1)
    throw InputError(path, "cells", "must be [nx, ny], positive integers", c.dump());
  if (static_cast<double>(c[0].get<long long>()) * static_cast<double>(c[1].get<long long>()) >
      ElevationMap::kMaxCells)
    throw InputError(path, "cells", "more than 40 million cells", c.dump());
  const nlohmann::json& layers = field("layers");
  if (!layers.is_object() || !layers.contains(ElevationMap::kElevation))
    throw InputError(path, "layers", "must name at least the \"elevation\" layer file",
                     layers.dump());
  const double res = r.get<double>();
  const int nx = c[0].get<int>(), ny = c[1].get<int>();
  const fs::path dir = fs::path(path).parent_path();
  // Every layer file named and sized right before the map's memory is taken.
  for (const auto& [name, file] : layers.items()) {
    if (!file.is_string())
      throw InputError(path, "layers." + name, "must be a file name", file.dump());
    const std::string lp = layerPath(dir, path, name, file.get<std::string>());
    std::error_code ec;
    const auto size = fs::file_size(lp, ec);
    if (ec) throw InputError(lp, "layers." + name, "cannot open the layer file");
    if (size < static_cast<std::uintmax_t>(nx) * ny * sizeof(float))
      throw InputError(lp, "layers." + name, "too small for the header's cells",
                       fmt::format("{} bytes for {} x {} cells", size, nx, ny));
  }
  const Vec2 origin(o[0].get<double>(), o[1].get<double>());
  // The constructor snaps the origin to whole cells; a saved map's origin always is one.
  ElevationMap map(Bounds{origin, origin + res * Vec2(nx, ny)}, res);
  if ((map.origin() - origin).norm() > 1e-6 * res)
    throw InputError(path, "origin", "must be a whole multiple of the resolution", o.dump());
  if (map.cellsX() != nx || map.cellsY() != ny)
    throw InputError(path, "cells", "cannot build a grid of that size at that origin", c.dump());
  for (const auto& [name, file] : layers.items()) {
    const std::string lp = layerPath(dir, path, name, file.get<std::string>());
    Eigen::MatrixXf m = readNpy(lp, path, nx, ny);
    if (name == ElevationMap::kElevation)
      map.elevationLayer() = std::move(m);
    else
      map.addLayer(name) = std::move(m);
  }
  return map;
}

}  // namespace wos
