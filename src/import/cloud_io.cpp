// PLY and PCD readers: small, bounded parsers of the vertex positions only.
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "wos/core/error.hpp"
#include "wos/core/yaml_reader.hpp"
#include "wos/import/point_cloud.hpp"

namespace wos::importer {

namespace {

// Scalar types of PLY and PCD.
enum class Scalar { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };

int sizeOf(Scalar t) {
  switch (t) {
    case Scalar::I8:
    case Scalar::U8:
      return 1;
    case Scalar::I16:
    case Scalar::U16:
      return 2;
    case Scalar::I32:
    case Scalar::U32:
    case Scalar::F32:
      return 4;
    default:
      return 8;
  }
}

std::optional<Scalar> plyType(const std::string& s) {
  if (s == "char" || s == "int8") return Scalar::I8;
  if (s == "uchar" || s == "uint8") return Scalar::U8;
  if (s == "short" || s == "int16") return Scalar::I16;
  if (s == "ushort" || s == "uint16") return Scalar::U16;
  if (s == "int" || s == "int32") return Scalar::I32;
  if (s == "uint" || s == "uint32") return Scalar::U32;
  if (s == "float" || s == "float32") return Scalar::F32;
  if (s == "double" || s == "float64") return Scalar::F64;
  return std::nullopt;
}

// Decodes one scalar of type t at p (at least sizeOf(t) bytes), in the given byte order.
double decode(const unsigned char* p, Scalar t, bool bigEndian) {
  unsigned char b[8];
  const int n = sizeOf(t);
  for (int i = 0; i < n; ++i) b[i] = bigEndian ? p[n - 1 - i] : p[i];
  switch (t) {
    case Scalar::I8:
      return static_cast<signed char>(b[0]);
    case Scalar::U8:
      return b[0];
    case Scalar::I16: {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case Scalar::U16: {
      std::uint16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    case Scalar::I32: {
      std::int32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Scalar::U32: {
      std::uint32_t v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Scalar::I64: {
      std::int64_t v;
      std::memcpy(&v, b, 8);
      return static_cast<double>(v);
    }
    case Scalar::U64: {
      std::uint64_t v;
      std::memcpy(&v, b, 8);
      return static_cast<double>(v);
    }
    case Scalar::F32: {
      float v;
      std::memcpy(&v, b, 4);
      return v;
    }
    case Scalar::F64: {
      double v;
      std::memcpy(&v, b, 8);
      return v;
    }
  }
  return 0;
}

// The header lines up to and including `endLine` (or the first line starting with it), at most
// 1 MiB; `bodyStart` is set to the offset just past it.
std::vector<std::string> headerLines(const std::string& bytes, const std::string& source,
                                     const std::string& endKeyword, std::size_t& bodyStart) {
  constexpr std::size_t kMaxHeader = 1 << 20;
  std::vector<std::string> lines;
  std::size_t pos = 0;
  while (true) {
    if (pos >= bytes.size() || pos > kMaxHeader)
      throw InputError(source, "header",
                       fmt::format("no '{}' line within the first {} bytes", endKeyword,
                                   std::min(bytes.size(), kMaxHeader)));
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    std::string line = bytes.substr(pos, std::min(end - pos, std::size_t{4096}));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end + 1;
    lines.push_back(line);
    std::istringstream ss(line);
    std::string first;
    ss >> first;
    if (first == endKeyword) break;
  }
  bodyStart = std::min(pos, bytes.size());
  return lines;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream ss(line);
  std::vector<std::string> w;
  for (std::string s; ss >> s;) w.push_back(s);
  return w;
}

// A non-negative integer token, or nullopt.
std::optional<std::uint64_t> count(const std::string& s) {
  if (s.empty() || s.size() > 19 || !std::all_of(s.begin(), s.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c));
      }))
    return std::nullopt;
  return std::stoull(s);
}

// Values of a PLY or PCD body, one by one: whitespace-separated numbers (ASCII) or packed
// scalars (binary, in the given byte order).
class Reader {
 public:
  Reader(const std::string& bytes, std::size_t pos, bool ascii, bool bigEndian)
      : s_(bytes), pos_(pos), ascii_(ascii), big_(bigEndian) {}
  /// True for an ASCII body.
  bool ascii() const { return ascii_; }
  /// The next value of type t; false at the end of the data or on a token that is not a number
  /// (then bad() holds it).
  bool read(Scalar t, double& v) {
    if (!ascii_) {
      const std::size_t n = static_cast<std::size_t>(sizeOf(t));
      if (remaining() < n) return false;
      v = decode(reinterpret_cast<const unsigned char*>(s_.data()) + pos_, t, big_);
      pos_ += n;
      return true;
    }
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    if (pos_ >= s_.size()) return false;
    std::size_t end = pos_;
    while (end < s_.size() && !std::isspace(static_cast<unsigned char>(s_[end]))) ++end;
    char buf[64];
    const std::size_t len = end - pos_, n = std::min(len, sizeof buf - 1);
    std::memcpy(buf, s_.data() + pos_, n);
    buf[n] = 0;
    pos_ = end;
    char* stop = nullptr;
    v = std::strtod(buf, &stop);
    if (len >= sizeof buf || stop != buf + n) {
      bad_ = buf;
      return false;
    }
    return true;
  }
  /// The token that was not a number ("" if none).
  const std::string& bad() const { return bad_; }
  /// Bytes left.
  std::size_t remaining() const { return s_.size() - std::min(pos_, s_.size()); }

 private:
  const std::string& s_;
  std::size_t pos_;
  bool ascii_, big_;
  std::string bad_;
};

void addPoint(CloudPoints& out, double x, double y, double z) {
  const Eigen::Vector3f p(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
  if (p.allFinite())
    out.points.push_back(p);
  else
    ++out.skipped;
}

struct PlyProperty {
  std::string name;
  Scalar type = Scalar::F32;
  bool list = false;
  Scalar countType = Scalar::U8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

}  // namespace

CloudPoints parsePly(const std::string& bytes, const std::string& source) {
  if (bytes.compare(0, 3, "ply") != 0 || bytes.size() < 4 || (bytes[3] != '\n' && bytes[3] != '\r'))
    throw InputError(source, "magic", "not a PLY file (no 'ply' first line)");
  std::size_t body = 0;
  const auto lines = headerLines(bytes, source, "end_header", body);
  enum class Format { Ascii, Little, Big } format = Format::Ascii;
  bool haveFormat = false;
  std::vector<PlyElement> elements;
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
    const auto w = words(lines[i]);
    const std::string field = fmt::format("header line {}", i + 1);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0")
        throw InputError(source, field, "expected 'format TYPE 1.0'", lines[i]);
      if (w[1] == "ascii")
        format = Format::Ascii;
      else if (w[1] == "binary_little_endian")
        format = Format::Little;
      else if (w[1] == "binary_big_endian")
        format = Format::Big;
      else
        throw InputError(source, field, "unknown format", w[1]);
      haveFormat = true;
    } else if (w[0] == "element") {
      const auto n = w.size() == 3 ? count(w[2]) : std::nullopt;
      if (!n) throw InputError(source, field, "expected 'element NAME COUNT'", lines[i]);
      elements.push_back({w[1], *n, {}});
    } else if (w[0] == "property") {
      if (elements.empty())
        throw InputError(source, field, "a property before any element", lines[i]);
      PlyProperty p;
      if (w.size() == 5 && w[1] == "list") {
        const auto ct = plyType(w[2]), it = plyType(w[3]);
        if (!ct || !it || *ct == Scalar::F32 || *ct == Scalar::F64)
          throw InputError(source, field, "bad list property types", lines[i]);
        p = {w[4], *it, true, *ct};
      } else if (w.size() == 3) {
        const auto t = plyType(w[1]);
        if (!t) throw InputError(source, field, "unknown property type", w[1]);
        p = {w[2], *t, false, Scalar::U8};
      } else {
        throw InputError(source, field, "expected 'property TYPE NAME'", lines[i]);
      }
      elements.back().properties.push_back(p);
    } else {
      throw InputError(source, field, "unknown header keyword", w[0]);
    }
  }
  if (!haveFormat) throw InputError(source, "format", "missing 'format' line");
  const auto vertex = std::find_if(elements.begin(), elements.end(),
                                   [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == elements.end()) throw InputError(source, "vertex", "no 'element vertex'");
  int ix = -1, iy = -1, iz = -1;
  for (std::size_t k = 0; k < vertex->properties.size(); ++k) {
    const PlyProperty& p = vertex->properties[k];
    if (p.list) continue;
    if (p.name == "x") ix = static_cast<int>(k);
    if (p.name == "y") iy = static_cast<int>(k);
    if (p.name == "z") iz = static_cast<int>(k);
  }
  if (ix < 0 || iy < 0 || iz < 0)
    throw InputError(source, "vertex", "needs scalar properties x, y and z");

  Reader in(bytes, body, format == Format::Ascii, format == Format::Big);
  CloudPoints out;
  const std::size_t vertexIndex = static_cast<std::size_t>(vertex - elements.begin());
  for (std::size_t e = 0; e <= vertexIndex; ++e) {
    const PlyElement& el = elements[e];
    // The smallest encoding of one item: a bound on the count before anything is reserved.
    std::size_t minItem = 0;
    for (const PlyProperty& p : el.properties)
      minItem += in.ascii() ? 2 : static_cast<std::size_t>(sizeOf(p.list ? p.countType : p.type));
    if (minItem > 0 && el.count > (in.remaining() + (in.ascii() ? 1 : 0)) / minItem)
      throw InputError(
          source, "element " + el.name,
          fmt::format("the count exceeds what the {} bytes of data can hold", in.remaining()),
          std::to_string(el.count));
    if (e == vertexIndex) out.points.reserve(static_cast<std::size_t>(el.count));
    double xyz[3] = {0, 0, 0};
    for (std::uint64_t item = 0; item < el.count; ++item) {
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const PlyProperty& p = el.properties[k];
        double v = 0;
        const auto where = [&] { return fmt::format("element {}[{}].{}", el.name, item, p.name); };
        if (!in.read(p.list ? p.countType : p.type, v))
          throw InputError(source, where(), in.bad().empty() ? "truncated file" : "not a number",
                           in.bad());
        if (p.list) {
          if (!(v >= 0 && v == std::floor(v)))
            throw InputError(source, where(), "bad list length", fmt::format("{}", v));
          double element = 0;
          for (double j = 0; j < v; ++j)
            if (!in.read(p.type, element))
              throw InputError(source, where(), "truncated file", in.bad());
          continue;
        }
        if (static_cast<int>(k) == ix) xyz[0] = v;
        if (static_cast<int>(k) == iy) xyz[1] = v;
        if (static_cast<int>(k) == iz) xyz[2] = v;
      }
      if (e == vertexIndex) addPoint(out, xyz[0], xyz[1], xyz[2]);
    }
  }
  return out;
}

CloudPoints parsePcd(const std::string& bytes, const std::string& source) {
  std::size_t body = 0;
  const auto lines = headerLines(bytes, source, "DATA", body);
  std::vector<std::string> fields, types;
  std::vector<std::uint64_t> sizes, counts;
  std::optional<std::uint64_t> points, width, height;
  std::string data;
  const auto numbers = [&](const std::vector<std::string>& w, const std::string& key) {
    std::vector<std::uint64_t> v;
    for (std::size_t i = 1; i < w.size(); ++i) {
      const auto n = count(w[i]);
      if (!n) throw InputError(source, key, "expected non-negative integers", w[i]);
      v.push_back(*n);
    }
    return v;
  };
  for (const std::string& line : lines) {
    const auto w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS")
      fields.assign(w.begin() + 1, w.end());
    else if (key == "TYPE")
      types.assign(w.begin() + 1, w.end());
    else if (key == "SIZE")
      sizes = numbers(w, key);
    else if (key == "COUNT")
      counts = numbers(w, key);
    else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      const auto v = numbers(w, key);
      if (v.size() != 1) throw InputError(source, key, "expected one integer", line);
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v[0];
    } else if (key == "DATA") {
      if (w.size() != 2) throw InputError(source, "DATA", "expected 'DATA ascii|binary'", line);
      data = w[1];
    } else {
      throw InputError(source, key, "unknown header keyword", key);
    }
  }
  if (fields.empty()) throw InputError(source, "FIELDS", "missing");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (types.size() != fields.size() || sizes.size() != fields.size() ||
      counts.size() != fields.size())
    throw InputError(
        source, "FIELDS", "FIELDS, SIZE, TYPE and COUNT must have equal lengths",
        fmt::format("{}, {}, {}, {}", fields.size(), sizes.size(), types.size(), counts.size()));
  std::vector<Scalar> scalar(fields.size());
  std::size_t record = 0, values = 0;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string& t = types[i];
    const std::uint64_t n = sizes[i];
    std::optional<Scalar> st;
    if (t == "F" && n == 4) st = Scalar::F32;
    if (t == "F" && n == 8) st = Scalar::F64;
    if (t == "I")
      st = n == 1   ? Scalar::I8
           : n == 2 ? Scalar::I16
           : n == 4 ? Scalar::I32
           : n == 8 ? std::optional(Scalar::I64)
                    : std::nullopt;
    if (t == "U")
      st = n == 1   ? Scalar::U8
           : n == 2 ? Scalar::U16
           : n == 4 ? Scalar::U32
           : n == 8 ? std::optional(Scalar::U64)
                    : std::nullopt;
    if (!st)
      throw InputError(source, "TYPE", "unsupported type/size of field " + fields[i],
                       fmt::format("{}{}", t, n));
    if (counts[i] == 0 || counts[i] > 1 << 16)
      throw InputError(source, "COUNT", "must lie in [1, 65536]", std::to_string(counts[i]));
    scalar[i] = *st;
    record += static_cast<std::size_t>(n * counts[i]);
    values += static_cast<std::size_t>(counts[i]);
  }
  int ix = -1, iy = -1, iz = -1;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i] == "x") ix = static_cast<int>(i);
    if (fields[i] == "y") iy = static_cast<int>(i);
    if (fields[i] == "z") iz = static_cast<int>(i);
  }
  if (ix < 0 || iy < 0 || iz < 0) throw InputError(source, "FIELDS", "needs x, y and z");
  if (!points) {
    if (!width || !height) throw InputError(source, "POINTS", "missing (and no WIDTH and HEIGHT)");
    points = *width * *height;
  }
  if (data != "ascii" && data != "binary")
    throw InputError(source, "DATA",
                     "expected ascii or binary (binary_compressed is not supported)", data);
  Reader in(bytes, body, data == "ascii", false);
  const std::size_t minItem = data == "ascii" ? 2 * values : record;
  if (*points > (in.remaining() + (in.ascii() ? 1 : 0)) / minItem)
    throw InputError(source, "POINTS",
                     fmt::format("exceeds what the {} bytes of data can hold", in.remaining()),
                     std::to_string(*points));
  CloudPoints out;
  out.points.reserve(static_cast<std::size_t>(*points));
  for (std::uint64_t k = 0; k < *points; ++k) {
    double xyz[3] = {0, 0, 0};
    for (std::size_t i = 0; i < fields.size(); ++i)
      for (std::uint64_t c = 0; c < counts[i]; ++c) {
        double v = 0;
        if (!in.read(scalar[i], v))
          throw InputError(source, fmt::format("point {}.{}", k, fields[i]),
                           in.bad().empty() ? "truncated file" : "not a number", in.bad());
        if (c == 0 && static_cast<int>(i) == ix) xyz[0] = v;
        if (c == 0 && static_cast<int>(i) == iy) xyz[1] = v;
        if (c == 0 && static_cast<int>(i) == iz) xyz[2] = v;
      }
    addPoint(out, xyz[0], xyz[1], xyz[2]);
  }
  return out;
}

CloudPoints readPointCloud(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".ply" && ext != ".pcd")
    throw InputError(path, "extension", "expected a .ply or .pcd point cloud", ext);
  const std::string bytes = readTextFile(path);
  return ext == ".ply" ? parsePly(bytes, path) : parsePcd(bytes, path);
}

}  // namespace wos::importer
