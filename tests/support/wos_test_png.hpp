#pragma once
/// @file wos_test_png.hpp
/// A decoded PNG with pixel access (through cairo, as the pictures are written) and a colour
/// comparison for gtest. The pictures are opaque: straight and premultiplied alpha agree.

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <utility>

#include "wos/viz/colormap.hpp"

namespace wos::test {

/// A PNG file decoded in memory.
class Png {
 public:
  /// Decodes `p`; ok() is false if it cannot be read.
  explicit Png(const std::filesystem::path& p)
      : s_(cairo_image_surface_create_from_png(p.c_str())) {}
  ~Png() { cairo_surface_destroy(s_); }
  Png(const Png&) = delete;
  Png& operator=(const Png&) = delete;
  /// True if the file was decoded.
  bool ok() const { return cairo_surface_status(s_) == CAIRO_STATUS_SUCCESS; }
  /// Width [px].
  int width() const { return cairo_image_surface_get_width(s_); }
  /// Height [px].
  int height() const { return cairo_image_surface_get_height(s_); }
  /// Colour of the pixel containing (x, y) [px] (0 <= x < width, 0 <= y < height).
  viz::Rgba at(double x, double y) const {
    const int ix = static_cast<int>(std::floor(x)), iy = static_cast<int>(std::floor(y));
    const unsigned char* row = cairo_image_surface_get_data(s_) +
                               static_cast<std::ptrdiff_t>(iy) * cairo_image_surface_get_stride(s_);
    const std::uint32_t v = reinterpret_cast<const std::uint32_t*>(row)[ix];
    return {((v >> 16) & 0xff) / 255.0, ((v >> 8) & 0xff) / 255.0, (v & 0xff) / 255.0,
            ((v >> 24) & 0xff) / 255.0};
  }

 private:
  cairo_surface_t* s_;
};

/// Width and height of a PNG file [px] ({0, 0} if it cannot be read).
inline std::pair<int, int> pngSize(const std::filesystem::path& p) {
  const Png png(p);
  return png.ok() ? std::pair<int, int>{png.width(), png.height()} : std::pair<int, int>{0, 0};
}

/// True (as a gtest assertion) if the colours agree channel by channel within `tol` (alpha
/// ignored).
inline ::testing::AssertionResult near(const viz::Rgba& got, const viz::Rgba& want, double tol) {
  if (std::abs(got.r - want.r) <= tol && std::abs(got.g - want.g) <= tol &&
      std::abs(got.b - want.b) <= tol)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "got (" << got.r << ", " << got.g << ", " << got.b << "), want (" << want.r << ", "
         << want.g << ", " << want.b << ")";
}

}  // namespace wos::test
