#include "wos/viz/drawable.hpp"

#include <cairo-svg.h>

#include <algorithm>
#include <cctype>

#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"

namespace wos::viz {

PictureFormat pictureFormatOf(const std::string& path) {
  std::string lp = path;
  std::transform(lp.begin(), lp.end(), lp.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto endsWith = [&](const std::string& ext) {
    return lp.size() >= ext.size() && lp.compare(lp.size() - ext.size(), ext.size(), ext) == 0;
  };
  if (endsWith(".png")) return PictureFormat::Png;
  if (endsWith(".svg")) return PictureFormat::Svg;
  throw InputError(path, "", "the picture's file name must end in .png or .svg", path);
}

void Drawable::save(const std::string& path) const {
  const PictureFormat format = pictureFormatOf(path);
  OutputFile file(path, "picture");  // written beside the target, renamed once complete
  const std::string& temp = file.temporaryPath();
  const int w = width(), h = height();
  cairo_surface_t* target = format == PictureFormat::Png
                                ? cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h)
                                : cairo_svg_surface_create(temp.c_str(), w, h);
  cairo_t* cr = cairo_create(target);
  render(cr);
  cairo_destroy(cr);
  cairo_status_t status = cairo_surface_status(target);
  if (status == CAIRO_STATUS_SUCCESS) {
    if (format == PictureFormat::Png) {
      status = cairo_surface_write_to_png(target, temp.c_str());
    } else {
      cairo_surface_finish(target);
      status = cairo_surface_status(target);
    }
  }
  cairo_surface_destroy(target);
  if (status != CAIRO_STATUS_SUCCESS)
    throw InputError(path, "", "cannot write the picture", cairo_status_to_string(status));
  file.commit();
}

}  // namespace wos::viz
