#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "wos/viz/colormap.hpp"

namespace wos::viz {
namespace {

TEST(Viridis, EndpointsAndClamping) {
  EXPECT_NEAR(viridis(0.0).r, 0.267004, 1e-6);
  EXPECT_NEAR(viridis(0.0).b, 0.329415, 1e-6);
  EXPECT_NEAR(viridis(1.0).r, 0.993248, 1e-6);
  EXPECT_NEAR(viridis(1.0).g, 0.906157, 1e-6);
  EXPECT_EQ(viridis(-3.0), viridis(0.0));
  EXPECT_EQ(viridis(7.0), viridis(1.0));
  EXPECT_EQ(viridis(std::nan("")), viridis(0.0));
}

TEST(Viridis, LightnessIncreasesMonotonically) {
  // A perceptual colormap: relative luminance grows along the scale.
  double last = -1.0;
  for (int i = 0; i <= 100; ++i) {
    const Rgba c = viridis(i / 100.0);
    const double y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(y, last) << "at t = " << i / 100.0;
    last = y;
  }
}

TEST(Rgba, ShadedAndHex) {
  const Rgba c{0.5, 0.2, 1.0, 0.5};
  EXPECT_EQ(c.shaded(0.5), (Rgba{0.25, 0.1, 0.5, 0.5}));
  EXPECT_EQ(c.shaded(2.0), (Rgba{1.0, 1.0, 1.0, 0.5}));
  EXPECT_EQ(parseHex("#ff0080"), (Rgba{1.0, 0.0, 128 / 255.0, 1.0}));
  EXPECT_DOUBLE_EQ(parseHex("#00000040").a, 64 / 255.0);
  EXPECT_THROW(parseHex("ff0080"), std::invalid_argument);
  EXPECT_THROW(parseHex("#ff00"), std::invalid_argument);
  EXPECT_THROW(parseHex("#gg0000"), std::invalid_argument);
}

}  // namespace
}  // namespace wos::viz
