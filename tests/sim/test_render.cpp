#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>

#include "sim_test_util.hpp"
#include "wos/sim/offscreen_renderer.hpp"

namespace wos::sim {
namespace {

TEST(OffscreenRenderer, RendersTheSceneHeadless) {
  const Simulation sim(testing::flatScenario(), testing::robotXml());
  std::unique_ptr<OffscreenRenderer> renderer;
  try {
    renderer = std::make_unique<OffscreenRenderer>(sim.model());
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "no EGL here: " << e.what();
  }
  std::vector<std::uint8_t> rgb;
  CameraView view;
  view.lookAt = Vec3(0, 0, 0.7);
  renderer->render(sim.data(), view, rgb);
  ASSERT_EQ(rgb.size(), static_cast<std::size_t>(renderer->width() * renderer->height() * 3));
  // The robot in front of the sky: the picture is not one flat colour.
  const auto [lo, hi] = std::minmax_element(rgb.begin(), rgb.end());
  EXPECT_GT(*hi - *lo, 100);
  // The centre pixel sees the robot or the floor, not the bright sky of the top row.
  const std::size_t centre = (static_cast<std::size_t>(renderer->height() / 2) * renderer->width() +
                              renderer->width() / 2) *
                             3;
  EXPECT_NE(rgb[centre], rgb[0]);
}

}  // namespace
}  // namespace wos::sim
