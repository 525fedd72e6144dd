#include "wos/sim/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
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

}  // namespace

double sceneBottom(const Scenario& s, const SceneOptions& options) {
  return lowestLevel(s) - options.depthBelowLowest;
}

std::string sceneXml(const Scenario& s, const std::string& robotXml, const SceneOptions& options) {
  const std::string tag = "<worldbody>";
  const std::size_t at = robotXml.find(tag);
  if (at == std::string::npos) throw std::runtime_error("robot MJCF has no <worldbody>");
  const double lowest = lowestLevel(s);
  const double bottom = sceneBottom(s, options);

  std::string world = "\n    <!-- world of stairs generated from scenario '" + s.name + "' -->\n";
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
        "material=\"wos_ground\" friction=\"1 0.005 0.0001\"/>\n",
        cx, cy, 0.5 * (top + bottom), hx, hy, std::max(0.5 * (top - bottom), 1e-3));
  }
  for (std::size_t i = 0; i < s.patches.size(); ++i) {
    const Patch& p = s.patches[i];
    const double halfHeight = std::max(0.5 * (p.height - bottom), 1e-3);
    world += fmt::format(
        "    <geom name=\"patch_{}\" type=\"box\" pos=\"{} {} {}\" size=\"{} {} {}\" "
        "euler=\"0 0 {}\" rgba=\"{}\" friction=\"1 0.005 0.0001\"/>\n",
        i, p.center.x(), p.center.y(), p.height - halfHeight, 0.5 * p.size.x(),
        0.5 * p.size.y(), halfHeight, p.yaw, colourFor(p.height, lowest));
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
