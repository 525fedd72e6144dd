#include "wos/sim/scene.hpp"

#include <mujoco/mujoco.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <stdexcept>

namespace wos::sim {

namespace {

double lowestLevel(const Scenario& s) {
  double lowest = s.ground.value_or(0.0);
  if (!s.ground && !s.patches.empty()) lowest = s.patches.front().height;
  for (const Patch& p : s.patches) lowest = std::min(lowest, p.height);
  return lowest;
}

// A colour for a top height: low levels grey-blue, higher ones warmer; tall walls dark grey.
std::string colourFor(double height, double lowest) {
  const double rel = height - lowest;
  if (rel > 0.4) return "0.35 0.35 0.38 1";
  const double t = std::clamp(rel / 0.3, 0.0, 1.0);
  return fmt::format("{:.3f} {:.3f} {:.3f} 1", 0.55 + 0.35 * t, 0.6 + 0.15 * t, 0.68 - 0.3 * t);
}

// Text safe inside an XML comment: letters, digits and " _.,:()+" kept, anything else
// (a "-->" that would close the comment, '<', '&', quotes) as '_'.
std::string commentSafe(const std::string& text) {
  std::string out;
  for (const char c : text)
    out.push_back(std::isalnum(static_cast<unsigned char>(c)) || std::strchr(" _.,:()+", c) ? c
                                                                                            : '_');
  return out;
}

}  // namespace

double sceneBottom(const Scenario& s, const SceneOptions& options) {
  return lowestLevel(s) - options.depthBelowLowest;
}

double hiddenObstacleZ(const Scenario& s, const SceneOptions& options) {
  return sceneBottom(s, options) - 100.0;
}

std::string movingObstacleBodyName(std::size_t i) {
  return fmt::format("moving_obstacle_{}", i);
}

std::string sceneXml(const Scenario& s, const std::string& robotXml, const SceneOptions& options) {
  const std::string tag = "<worldbody>";
  const std::size_t at = robotXml.find(tag);
  if (at == std::string::npos) throw std::runtime_error("robot MJCF has no <worldbody>");
  const double lowest = lowestLevel(s);
  const double bottom = sceneBottom(s, options);

  std::string world =
      "\n    <!-- world of stairs generated from scenario '" + commentSafe(s.name) + "' -->\n";
  world +=
      "    <light name=\"sun\" directional=\"true\" pos=\"0 0 6\" dir=\"0.3 0.2 -1\" "
      "diffuse=\"0.6 0.6 0.6\" specular=\"0.1 0.1 0.1\" castshadow=\"true\"/>\n"
      "    <light name=\"fill\" directional=\"true\" pos=\"0 0 6\" dir=\"-0.3 -0.2 -1\" "
      "diffuse=\"0.3 0.3 0.3\" specular=\"0 0 0\" castshadow=\"false\"/>\n";
  if (s.ground) {
    const double top = *s.ground;
    const double hx = 0.5 * (s.bounds.max.x() - s.bounds.min.x()) + options.groundMargin;
    const double hy = 0.5 * (s.bounds.max.y() - s.bounds.min.y()) + options.groundMargin;
    const double cx = 0.5 * (s.bounds.max.x() + s.bounds.min.x());
    const double cy = 0.5 * (s.bounds.max.y() + s.bounds.min.y());
    world += fmt::format(
        "    <geom name=\"ground\" type=\"box\" pos=\"{} {} {}\" size=\"{} {} {}\" "
        "material=\"wos_ground\" group=\"0\" friction=\"1 0.005 0.0001\"/>\n",
        cx, cy, 0.5 * (top + bottom), hx, hy, std::max(0.5 * (top - bottom), 1e-3));
  }
  for (std::size_t i = 0; i < s.patches.size(); ++i) {
    const Patch& p = s.patches[i];
    const double halfHeight = std::max(0.5 * (p.height - bottom), 1e-3);
    world += fmt::format(
        "    <geom name=\"patch_{}\" type=\"box\" pos=\"{} {} {}\" size=\"{} {} {}\" "
        "euler=\"0 0 {}\" rgba=\"{}\" group=\"0\" friction=\"1 0.005 0.0001\"/>\n",
        i, p.center.x(), p.center.y(), p.height - halfHeight, 0.5 * p.size.x(), 0.5 * p.size.y(),
        halfHeight, p.yaw, colourFor(p.height, lowest));
  }
  // Moving obstacles (the dynamic Maze, Sec. 4.5): mocap boxes of the same prism as a patch,
  // placed as at t = 0 (far below the world while absent); Simulation::updateMovingObstacles
  // moves them. They touch the robot (whose geoms have contype 2) but not the static world.
  for (std::size_t i = 0; i < s.movingObstacles.size(); ++i) {
    const MovingObstacle& o = s.movingObstacles[i];
    const Patch p = o.at(0.0);
    const double halfHeight = std::max(0.5 * (p.height - bottom), 1e-3);
    const double z = o.activeAt(0.0) ? p.height - halfHeight : hiddenObstacleZ(s, options);
    world += fmt::format(
        "    <body name=\"{}\" mocap=\"true\" pos=\"{} {} {}\" euler=\"0 0 {}\">\n"
        "      <geom name=\"moving_obstacle_geom_{}\" type=\"box\" size=\"{} {} {}\" "
        "group=\"0\" contype=\"0\" conaffinity=\"2\" rgba=\"0.8 0.35 0.2 1\" "
        "friction=\"1 0.005 0.0001\"/>\n"
        "    </body>\n",
        movingObstacleBodyName(i), p.center.x(), p.center.y(), z, p.yaw, i, 0.5 * p.size.x(),
        0.5 * p.size.y(), halfHeight);
  }
  const std::string assets =
      "  <asset>\n"
      "    <texture name=\"wos_grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.42 0.45 0.5\" "
      "rgb2=\"0.36 0.39 0.44\" width=\"256\" height=\"256\"/>\n"
      "    <material name=\"wos_ground\" texture=\"wos_grid\" texrepeat=\"8 8\" "
      "texuniform=\"true\"/>\n"
      "    <texture name=\"wos_sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.75 0.82 0.9\" "
      "rgb2=\"0.95 0.97 1\" width=\"256\" height=\"256\"/>\n"
      "  </asset>\n";
  std::string xml = robotXml;
  xml.insert(at + tag.size(), world);
  xml.insert(at, assets);
  return xml;
}

}  // namespace wos::sim
