#include "wos/viz/colormap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace wos::viz {
namespace {

// viridis sampled at t = k / 10, k = 0..10 (matplotlib's _viridis_data).
constexpr int kStops = 11;
constexpr std::array<std::array<double, 3>, kStops> kViridis{{
    {0.267004, 0.004874, 0.329415},
    {0.282623, 0.140926, 0.457517},
    {0.253935, 0.265254, 0.529983},
    {0.206756, 0.371758, 0.553117},
    {0.163625, 0.471133, 0.558148},
    {0.127568, 0.566949, 0.550556},
    {0.134692, 0.658636, 0.517649},
    {0.266941, 0.748751, 0.440573},
    {0.477504, 0.821444, 0.318195},
    {0.741388, 0.873449, 0.149561},
    {0.993248, 0.906157, 0.143936},
}};

}  // namespace

Rgba Rgba::shaded(double f) const {
  if (f <= 1.0) return {r * f, g * f, b * f, a};
  const double w = std::min(f - 1.0, 1.0);
  return {r + (1.0 - r) * w, g + (1.0 - g) * w, b + (1.0 - b) * w, a};
}

Rgba parseHex(const std::string& hex) {
  if ((hex.size() != 7 && hex.size() != 9) || hex[0] != '#')
    throw std::invalid_argument("expected #rrggbb or #rrggbbaa, got '" + hex + "'");
  const auto channel = [&](std::size_t i) {
    std::size_t used = 0;
    const std::string part = hex.substr(i, 2);
    const int v = std::stoi(part, &used, 16);
    if (used != 2) throw std::invalid_argument("not a hex colour: '" + hex + "'");
    return v / 255.0;
  };
  Rgba c{channel(1), channel(3), channel(5), 1.0};
  if (hex.size() == 9) c.a = channel(7);
  return c;
}

Rgba viridis(double t) {
  if (std::isnan(t)) t = 0.0;
  t = std::clamp(t, 0.0, 1.0) * (kStops - 1);
  const int i = std::min(static_cast<int>(std::floor(t)), kStops - 2);
  const double w = t - i;
  const auto& a = kViridis[static_cast<std::size_t>(i)];
  const auto& b = kViridis[static_cast<std::size_t>(i + 1)];
  return {a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]), 1.0};
}

}  // namespace wos::viz
