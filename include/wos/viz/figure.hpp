#pragma once
/// @file figure.hpp
/// A composite picture: several Drawables (charts, map views, other figures) side by side in a
/// row or stacked in a column, under an optional title, saved as one PNG or SVG. Figures nest,
/// so a grid is a column of rows.
///
/// @code
///   wos::viz::Figure fig(wos::viz::Figure::Layout::Row);
///   fig.setTitle("walk on rod");
///   fig.add(std::move(chart));                         // a TimeSeriesChart
///   wos::viz::MapPainter& top = fig.add(std::move(map));  // keep drawing on it
///   top.drawPolyline(comPath, wos::viz::palette::kInk);
///   fig.save("walk.png");
/// @endcode

#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "wos/viz/drawable.hpp"

namespace wos::viz {

/// Layout of a figure, in pixels.
struct FigureOptions {
  int margin = 0;          ///< border around the children [px]
  int gap = 8;             ///< space between children [px]
  int titleHeight = 44;    ///< height of the title band when there is a title [px]
  int titleIndent = 14;    ///< left indent of the title from the margin [px]
  double fontSize = 13.0;  ///< base font size [px] (the title is 1.4 times it)
};

/// Pictures placed in a row or a column; the figure owns them.
class Figure : public Drawable {
 public:
  /// How the children are placed.
  enum class Layout {
    Row,     ///< left to right, tops aligned
    Column,  ///< top to bottom, left edges aligned
  };

  /// An empty figure.
  explicit Figure(Layout layout = Layout::Row, FigureOptions options = {});

  /// Moves a picture into the figure (after the others) and returns it, so that one can go on
  /// drawing on it; the reference stays valid for the figure's lifetime.
  template <class D>
  std::decay_t<D>& add(D&& picture) {
    static_assert(std::is_base_of_v<Drawable, std::decay_t<D>>, "Figure::add needs a Drawable");
    auto owned = std::make_unique<std::decay_t<D>>(std::forward<D>(picture));
    std::decay_t<D>& ref = *owned;
    children_.push_back(std::move(owned));
    return ref;
  }
  /// Number of children.
  std::size_t size() const { return children_.size(); }
  /// Child i, in placement order; throws std::out_of_range.
  const Drawable& child(std::size_t i) const { return *children_.at(i); }
  /// Top-left corner of child i in the figure's pixels [px].
  std::pair<int, int> childOrigin(std::size_t i) const;

  /// Sets the title shown above the children.
  void setTitle(std::string title);
  /// Sets the subtitle shown after the title in a lighter colour.
  void setSubtitle(std::string subtitle);

  /// Picture width [px].
  int width() const override;
  /// Picture height [px].
  int height() const override;
  /// Paints the background, the title and every child at its place.
  void render(cairo_t* cr) const override;

 private:
  int titleBand() const;
  Layout layout_;
  FigureOptions opt_;
  std::vector<std::unique_ptr<Drawable>> children_;
  std::string title_, subtitle_;
};

}  // namespace wos::viz
