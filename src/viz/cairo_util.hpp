#pragma once
// Private helpers shared by the viz sources (not installed, not part of the API).

#include <cairo.h>

#include <string>

#include "wos/viz/colormap.hpp"

namespace wos::viz::detail {

/// Text colour of secondary text (subtitles, captions, marker labels).
inline constexpr Rgba kMutedInk{0.35, 0.35, 0.40, 1.0};

/// Sets the cairo source to a colour.
inline void setColour(cairo_t* cr, const Rgba& c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

/// Selects the sans-serif face at `size` [px].
inline void setFont(cairo_t* cr, double size, bool bold = false) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

/// Advance width of `text` in the current font [px].
inline double textWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, text.c_str(), &ext);
  return ext.x_advance;
}

/// Horizontal anchoring of text.
enum class Align { Left, Centre, Right };

/// Shows `text` with its baseline at y and its left edge, centre or right edge at x.
inline void showText(cairo_t* cr, const std::string& text, double x, double y,
                     Align align = Align::Left) {
  const double w = align == Align::Left ? 0.0 : textWidth(cr, text);
  cairo_move_to(cr, align == Align::Left ? x : align == Align::Centre ? x - 0.5 * w : x - w, y);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
}

/// Draws a title in bold at `size` and, after it, a subtitle in the muted colour at `subSize`.
inline void showTitle(cairo_t* cr, const std::string& title, const std::string& subtitle, double x,
                      double y, double size, double subSize) {
  setFont(cr, size, true);
  setColour(cr, palette::kInk);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, title.c_str());
  if (!subtitle.empty()) {
    setFont(cr, subSize);
    setColour(cr, kMutedInk);
    cairo_show_text(cr, ("   " + subtitle).c_str());
  }
  cairo_new_path(cr);
}

}  // namespace wos::viz::detail
