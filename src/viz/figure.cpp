#include "wos/viz/figure.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cairo_util.hpp"

namespace wos::viz {

Figure::Figure(Layout layout, FigureOptions options) : layout_(layout), opt_(options) {}

void Figure::setTitle(std::string title) {
  title_ = std::move(title);
}

void Figure::setSubtitle(std::string subtitle) {
  subtitle_ = std::move(subtitle);
}

int Figure::titleBand() const {
  return title_.empty() && subtitle_.empty() ? 0 : opt_.titleHeight;
}

std::pair<int, int> Figure::childOrigin(std::size_t i) const {
  if (i >= children_.size()) throw std::out_of_range("Figure::childOrigin: no such child");
  int x = opt_.margin, y = opt_.margin + titleBand();
  for (std::size_t k = 0; k < i; ++k) {
    if (layout_ == Layout::Row)
      x += children_[k]->width() + opt_.gap;
    else
      y += children_[k]->height() + opt_.gap;
  }
  return {x, y};
}

int Figure::width() const {
  int w = 0;
  for (std::size_t k = 0; k < children_.size(); ++k) {
    const int cw = children_[k]->width();
    w = layout_ == Layout::Row ? w + cw + (k > 0 ? opt_.gap : 0) : std::max(w, cw);
  }
  return std::max(1, w + 2 * opt_.margin);
}

int Figure::height() const {
  int h = 0;
  for (std::size_t k = 0; k < children_.size(); ++k) {
    const int ch = children_[k]->height();
    h = layout_ == Layout::Column ? h + ch + (k > 0 ? opt_.gap : 0) : std::max(h, ch);
  }
  return std::max(1, h + 2 * opt_.margin + titleBand());
}

void Figure::render(cairo_t* cr) const {
  cairo_save(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, 0, 0, width(), height());
  cairo_clip(cr);
  detail::setColour(cr, palette::kPaper);
  cairo_paint(cr);
  if (titleBand() > 0)
    detail::showTitle(cr, title_, subtitle_, opt_.margin + opt_.titleIndent,
                      opt_.margin + 0.62 * opt_.titleHeight + 0.5 * opt_.fontSize,
                      1.4 * opt_.fontSize, opt_.fontSize);
  for (std::size_t k = 0; k < children_.size(); ++k) {
    const auto [x, y] = childOrigin(k);
    cairo_save(cr);
    cairo_translate(cr, x, y);
    children_[k]->render(cr);
    cairo_restore(cr);
  }
  cairo_restore(cr);
}

}  // namespace wos::viz
