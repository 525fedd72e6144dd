#include "wos/import/heightmap.hpp"

#include <fmt/format.h>
#include <png.h>

#include <csetjmp>
#include <cstring>
#include <filesystem>
#include <limits>

#include "wos/core/error.hpp"
#include "wos/core/yaml_reader.hpp"

namespace wos::importer {

namespace {

// What the libpng callbacks share with decodeGrayPng. Only plain data: the decoding function
// uses setjmp/longjmp (libpng's error mechanism), which must not skip C++ destructors.
struct PngReadState {
  const unsigned char* data = nullptr;
  std::size_t size = 0, pos = 0;
  char message[256] = {};
  bool truncated = false;
};

void pngError(png_structp png, png_const_charp msg) {
  auto* st = static_cast<PngReadState*>(png_get_error_ptr(png));
  std::snprintf(st->message, sizeof st->message, "%s", msg);
  png_longjmp(png, 1);
}

void pngWarning(png_structp, png_const_charp) {}

void pngRead(png_structp png, png_bytep out, png_size_t n) {
  auto* st = static_cast<PngReadState*>(png_get_io_ptr(png));
  if (n > st->size - st->pos) {
    st->truncated = true;
    png_error(png, "truncated file");
  }
  std::memcpy(out, st->data + st->pos, n);
  st->pos += n;
}

// Header facts, then the pixels; returns 0 on success, else 1 (message in st), 2 colour type,
// 3 bit depth, 4 dimensions, 5 interlaced. `pixels` is only touched after the checks pass.
int decodeRaw(PngReadState* st, std::vector<std::uint16_t>* pixels, std::vector<unsigned char>* row,
              std::uint32_t* width, std::uint32_t* height, int* depth, int* colour) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, st, pngError, pngWarning);
  if (!png) return 1;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return 1;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return 1;
  }
  png_set_read_fn(png, st, pngRead);
  png_set_user_limits(png, 1u << 20, 1u << 20);
  png_read_info(png, info);
  *width = png_get_image_width(png, info);
  *height = png_get_image_height(png, info);
  *depth = png_get_bit_depth(png, info);
  *colour = png_get_color_type(png, info);
  int result = 0;
  if (*colour != PNG_COLOR_TYPE_GRAY)
    result = 2;
  else if (*depth != 8 && *depth != 16)
    result = 3;
  else if (static_cast<double>(*width) * *height > ElevationMap::kMaxCells)
    result = 4;
  else if (png_get_interlace_type(png, info) != PNG_INTERLACE_NONE)
    result = 5;
  if (result != 0) {
    png_destroy_read_struct(&png, &info, nullptr);
    return result;
  }
  // The data must at least be able to hold the image compressed at zlib's best ratio (~1032:1);
  // a header claiming more is refused before allocating.
  const double rawBytes = static_cast<double>(*width) * *height * (*depth / 8) + *height;
  if (rawBytes > 1100.0 * static_cast<double>(st->size) + 1e6) {
    std::snprintf(st->message, sizeof st->message, "the file is too small for %ux%u pixels", *width,
                  *height);
    png_destroy_read_struct(&png, &info, nullptr);
    return 1;
  }
  pixels->assign(static_cast<std::size_t>(*width) * *height, 0);
  const std::size_t rowBytes = png_get_rowbytes(png, info);
  row->assign(rowBytes, 0);
  png_bytep in = row->data();
  for (std::uint32_t y = 0; y < *height; ++y) {
    png_read_row(png, in, nullptr);
    std::uint16_t* out = pixels->data() + static_cast<std::size_t>(y) * *width;
    if (*depth == 8)
      for (std::uint32_t x = 0; x < *width; ++x) out[x] = in[x];
    else  // PNG stores 16-bit samples big-endian
      for (std::uint32_t x = 0; x < *width; ++x)
        out[x] = static_cast<std::uint16_t>((in[2 * x] << 8) | in[2 * x + 1]);
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return 0;
}

const char* colourName(int c) {
  switch (c) {
    case PNG_COLOR_TYPE_GRAY_ALPHA:
      return "grey + alpha";
    case PNG_COLOR_TYPE_PALETTE:
      return "palette";
    case PNG_COLOR_TYPE_RGB:
      return "RGB";
    case PNG_COLOR_TYPE_RGB_ALPHA:
      return "RGBA";
    default:
      return "unknown";
  }
}

}  // namespace

GrayImage decodeGrayPng(const std::string& bytes, const std::string& source) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kSignature, 8) != 0)
    throw InputError(source, "signature", "not a PNG file");
  PngReadState st;
  st.data = reinterpret_cast<const unsigned char*>(bytes.data());
  st.size = bytes.size();
  GrayImage img;
  std::uint32_t w = 0, h = 0;
  int depth = 0, colour = 0;
  std::vector<unsigned char> row;
  switch (decodeRaw(&st, &img.pixels, &row, &w, &h, &depth, &colour)) {
    case 0:
      break;
    case 2:
      throw InputError(source, "colour type", "expected a grayscale image without alpha",
                       colourName(colour));
    case 3:
      throw InputError(source, "bit depth", "expected 8 or 16 bits per pixel",
                       std::to_string(depth));
    case 4:
      throw InputError(source, "dimensions", "more than 40 million pixels",
                       fmt::format("{} x {}", w, h));
    case 5:
      throw InputError(source, "interlace", "interlaced PNGs are not supported", "Adam7");
    default:
      if (st.truncated)
        throw InputError(source, "data", "truncated file", fmt::format("{} bytes", bytes.size()));
      throw InputError(source, "png", "cannot decode", st.message);
  }
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.bitDepth = depth;
  return img;
}

GrayImage readGrayPng(const std::string& path) {
  return decodeGrayPng(readTextFile(path), path);
}

HeightmapSpec loadHeightmapSpec(const std::string& yamlPath) {
  const YAML::Node root = parseYaml(readTextFile(yamlPath), yamlPath);
  if (!root || root.IsNull()) throw InputError(yamlPath, "", "the height-map file is empty");
  YamlMap m(root, yamlPath, "");
  HeightmapSpec s;
  const std::filesystem::path dir = std::filesystem::path(yamlPath).parent_path();
  const std::string image =
      m.string("image", std::filesystem::path(yamlPath).filename().replace_extension(".png"));
  if (image.empty()) m.fail("image", "must not be empty");
  s.image = std::filesystem::path(image).is_absolute() ? image : (dir / image).string();
  s.resolution = m.number("resolution");
  if (!(s.resolution > 0))
    m.fail("resolution", "must be > 0 [m/px]", fmt::format("{}", s.resolution));
  s.origin = m.vec2("origin");
  s.heightScale = m.number("height_scale");
  if (s.heightScale == 0) m.fail("height_scale", "must not be 0 [m per grey level]", "0");
  s.heightOffset = m.number("height_offset", 0.0);
  const auto level = [&](const char* key) -> std::optional<long> {
    if (!m.has(key)) return std::nullopt;
    const long v = m.integer(key);
    if (v > 65535) m.fail(key, "a grey level must lie in [0, 65535]", std::to_string(v));
    return v;
  };
  s.nodata = level("nodata");
  s.hole = level("hole");
  if (s.nodata && s.hole && *s.nodata == *s.hole)
    m.fail("hole", "must differ from nodata", std::to_string(*s.hole));
  m.finish();
  return s;
}

HeightRaster toRaster(const GrayImage& image, const HeightmapSpec& spec) {
  HeightRaster r;
  r.width = image.width;
  r.height = image.height;
  r.pixelX = r.pixelY = spec.resolution;
  r.origin = spec.origin;
  r.values.resize(image.pixels.size());
  for (std::size_t k = 0; k < image.pixels.size(); ++k) {
    const long v = image.pixels[k];
    if (spec.nodata && v == *spec.nodata)
      r.values[k] = ElevationMap::kUnknown;
    else if (spec.hole && v == *spec.hole)
      r.values[k] = ElevationMap::kHole;
    else
      r.values[k] =
          static_cast<float>(spec.heightOffset + spec.heightScale * static_cast<double>(v));
  }
  return r;
}

ElevationMap importHeightmap(const std::string& yamlPath, const MapGeometry& geometry) {
  const HeightmapSpec spec = loadHeightmapSpec(yamlPath);
  const GrayImage img = readGrayPng(spec.image);
  if (img.bitDepth == 8)
    for (const auto& [key, v] : {std::pair{"nodata", spec.nodata}, std::pair{"hole", spec.hole}})
      if (v && *v > 255)
        throw InputError(yamlPath, key, "above the 8-bit image's largest grey level 255",
                         std::to_string(*v));
  return rasterToMap(toRaster(img, spec), geometry, yamlPath);
}

}  // namespace wos::importer
