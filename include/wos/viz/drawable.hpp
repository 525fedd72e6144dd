#pragma once
/// @file drawable.hpp
/// The common interface of every picture of the viz module (MapPainter, TimeSeriesChart, Figure):
/// a picture of fixed size in pixels that can paint itself into any cairo context, so pictures
/// can be composed into bigger ones (see Figure) and saved as PNG or SVG by file extension.

#include <cairo.h>

#include <string>

namespace wos::viz {

/// The file formats a picture can be saved in.
enum class PictureFormat {
  Png,  ///< raster, one pixel per picture pixel
  Svg,  ///< vector, one SVG unit per picture pixel
};

/// The format of a picture file from its extension (".png" or ".svg", any case). Throws
/// wos::InputError naming `path` for any other extension.
PictureFormat pictureFormatOf(const std::string& path);

/// A picture of fixed size that paints itself into a cairo context.
class Drawable {
 public:
  /// Virtual: pictures are held and composed through this interface.
  virtual ~Drawable() = default;

  /// Picture width [px].
  virtual int width() const = 0;
  /// Picture height [px].
  virtual int height() const = 0;
  /// Paints the whole picture, its background included, into the rectangle (0, 0, width(),
  /// height()) of the current user space of `cr` (translate or scale `cr` first to place it).
  /// Leaves the state of `cr` (source, transformation, clip, path) as it found it.
  virtual void render(cairo_t* cr) const = 0;

  /// Writes the picture: ".png" (raster) or ".svg" (vector), by extension. Throws
  /// wos::InputError for another extension or if the file cannot be written.
  void save(const std::string& path) const;

 protected:
  /// Only derived pictures are constructed.
  Drawable() = default;
  /// Copyable by derived classes that are.
  Drawable(const Drawable&) = default;
  /// Copy-assignable by derived classes that are.
  Drawable& operator=(const Drawable&) = default;
  /// Movable by derived classes.
  Drawable(Drawable&&) = default;
  /// Move-assignable by derived classes.
  Drawable& operator=(Drawable&&) = default;
};

}  // namespace wos::viz
