#include "wos/sim/scene.hpp"

#include "xml_document.hpp"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "wos/core/error.hpp"

namespace wos::sim {

namespace {

// The lowest top of the world [m]: of the patches, the ground and the terrain map's cells (0 if
// there is none).
double lowestLevel(const Scenario& s) {
  double lowest = std::numeric_limits<double>::infinity();
  if (s.ground) lowest = *s.ground;
  for (const Patch& p : s.patches) lowest = std::min(lowest, p.height);
  if (s.terrain) {
    const Eigen::MatrixXf& z = s.terrain->map->elevationLayer();
    for (Eigen::Index i = 0; i < z.size(); ++i)
      if (ElevationMap::isGround(z.data()[i])) lowest = std::min(lowest, double{z.data()[i]});
  }
  return std::isfinite(lowest) ? lowest : 0.0;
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

std::vector<TerrainBox> terrainBoxes(const ElevationMap& map, std::size_t limit) {
  const int nx = map.cellsX(), ny = map.cellsY();
  const Eigen::MatrixXf& z = map.elevationLayer();
  // taken(ix, iy): the cell is in a box already.
  std::vector<char> taken(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), 0);
  const auto isTaken = [&](int ix, int iy) -> char& {
    return taken[static_cast<std::size_t>(ix) * static_cast<std::size_t>(ny) +
                 static_cast<std::size_t>(iy)];
  };
  std::vector<TerrainBox> boxes;
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      const float h = z(ix, iy);
      if (isTaken(ix, iy) || !ElevationMap::isGround(h)) continue;
      if (boxes.size() == limit) {
        boxes.push_back({ix, iy, ix + 1, iy + 1, h});
        return boxes;
      }
      // The run along y, then as many columns along x as hold the same run.
      int iy1 = iy + 1;
      while (iy1 < ny && !isTaken(ix, iy1) && z(ix, iy1) == h) ++iy1;
      int ix1 = ix + 1;
      for (; ix1 < nx; ++ix1) {
        bool same = true;
        for (int j = iy; j < iy1 && same; ++j) same = !isTaken(ix1, j) && z(ix1, j) == h;
        if (!same) break;
      }
      for (int i = ix; i < ix1; ++i)
        for (int j = iy; j < iy1; ++j) isTaken(i, j) = 1;
      boxes.push_back({ix, iy, ix1, iy1, h});
    }
  }
  return boxes;
}

TerrainBox overlappedTerrainBox(const ElevationMap& map, const TerrainBox& b, int cells) {
  const Eigen::MatrixXf& z = map.elevationLayer();
  const auto holds = [&](int ix, int iy) {
    if (ix < 0 || iy < 0 || ix >= map.cellsX() || iy >= map.cellsY()) return false;
    const float h = z(ix, iy);
    return ElevationMap::isGround(h) && h >= b.height;
  };
  // Every cell of [ix0, ix1) x [iy0, iy1) holds.
  const auto strip = [&](int ix0, int ix1, int iy0, int iy1) {
    for (int ix = ix0; ix < ix1; ++ix)
      for (int iy = iy0; iy < iy1; ++iy)
        if (!holds(ix, iy)) return false;
    return true;
  };
  // Along x over the box's rows, then along y over the grown columns: the box is emitted as the
  // whole rectangle, so the rows taken in must hold across the corners the x growth added.
  TerrainBox g = b;
  for (int k = 0; k < cells && strip(g.ix0 - 1, g.ix0, g.iy0, g.iy1); ++k) --g.ix0;
  for (int k = 0; k < cells && strip(g.ix1, g.ix1 + 1, g.iy0, g.iy1); ++k) ++g.ix1;
  for (int k = 0; k < cells && strip(g.ix0, g.ix1, g.iy0 - 1, g.iy0); ++k) --g.iy0;
  for (int k = 0; k < cells && strip(g.ix0, g.ix1, g.iy1, g.iy1 + 1); ++k) ++g.iy1;
  return g;
}

double sceneBottom(const Scenario& s, const SceneOptions& options) {
  return lowestLevel(s) - options.depthBelowLowest;
}

double hiddenObstacleZ(const Scenario& s, const SceneOptions& options) {
  return sceneBottom(s, options) - 100.0;
}

std::string movingObstacleBodyName(std::size_t i) {
  return fmt::format("moving_obstacle_{}", i);
}

namespace {

// One element <name a="v" ...> built in `doc`.
tinyxml2::XMLElement* element(
    tinyxml2::XMLDocument& doc, const char* name,
    std::initializer_list<std::pair<const char*, std::string>> attributes) {
  tinyxml2::XMLElement* e = doc.NewElement(name);
  for (const auto& [key, value] : attributes) e->SetAttribute(key, value.c_str());
  return e;
}

}  // namespace

std::string sceneXml(const Scenario& s, const std::string& robotXml, const SceneOptions& options) {
  // The robot's MJCF as a tree: the world goes in as elements, never as text (a commented-out
  // <worldbody> or a name with "-->" cannot misplace it).
  tinyxml2::XMLDocument doc;
  if (doc.Parse(robotXml.c_str(), robotXml.size()) != tinyxml2::XML_SUCCESS)
    throw std::runtime_error(std::string("robot MJCF is not well-formed XML: ") + doc.ErrorStr());
  tinyxml2::XMLElement* root = doc.FirstChildElement("mujoco");
  if (root == nullptr) throw std::runtime_error("robot MJCF has no <mujoco> root element");
  tinyxml2::XMLElement* worldbody = root->FirstChildElement("worldbody");
  if (worldbody == nullptr) throw std::runtime_error("robot MJCF has no <worldbody>");
  const double lowest = lowestLevel(s);
  const double bottom = sceneBottom(s, options);
  const std::string friction = "1 0.005 0.0001";

  std::vector<tinyxml2::XMLNode*> world;
  world.push_back(doc.NewComment(
      (" world of stairs generated from scenario '" + commentSafe(s.name) + "' ").c_str()));
  world.push_back(element(doc, "light",
                          {{"name", "sun"},
                           {"directional", "true"},
                           {"pos", "0 0 6"},
                           {"dir", "0.3 0.2 -1"},
                           {"diffuse", "0.6 0.6 0.6"},
                           {"specular", "0.1 0.1 0.1"},
                           {"castshadow", "true"}}));
  world.push_back(element(doc, "light",
                          {{"name", "fill"},
                           {"directional", "true"},
                           {"pos", "0 0 6"},
                           {"dir", "-0.3 -0.2 -1"},
                           {"diffuse", "0.3 0.3 0.3"},
                           {"specular", "0 0 0"},
                           {"castshadow", "false"}}));
  if (s.ground) {
    const double top = *s.ground;
    const double hx = 0.5 * (s.bounds.max.x() - s.bounds.min.x()) + options.groundMargin;
    const double hy = 0.5 * (s.bounds.max.y() - s.bounds.min.y()) + options.groundMargin;
    const double cx = 0.5 * (s.bounds.max.x() + s.bounds.min.x());
    const double cy = 0.5 * (s.bounds.max.y() + s.bounds.min.y());
    world.push_back(
        element(doc, "geom",
                {{"name", "ground"},
                 {"type", "box"},
                 {"pos", fmt::format("{} {} {}", cx, cy, 0.5 * (top + bottom))},
                 {"size", fmt::format("{} {} {}", hx, hy, std::max(0.5 * (top - bottom), 1e-3))},
                 {"material", "wos_ground"},
                 {"group", "0"},
                 {"friction", friction}}));
  }
  for (std::size_t i = 0; i < s.patches.size(); ++i) {
    const Patch& p = s.patches[i];
    const double halfHeight = std::max(0.5 * (p.height - bottom), 1e-3);
    world.push_back(element(
        doc, "geom",
        {{"name", fmt::format("patch_{}", i)},
         {"type", "box"},
         {"pos", fmt::format("{} {} {}", p.center.x(), p.center.y(), p.height - halfHeight)},
         {"size", fmt::format("{} {} {}", 0.5 * p.size.x(), 0.5 * p.size.y(), halfHeight)},
         {"euler", fmt::format("0 0 {}", p.yaw)},
         {"rgba", colourFor(p.height, lowest)},
         {"group", "0"},
         {"friction", friction}}));
  }
  // The terrain map's ground: a box per rectangle of cells of one height, from its top down to the
  // bottom, with the patches' colours and contact parameters; holes and unknown cells stay empty
  // (the robot falls there, as into a scenario's holes). Each box reaches under its neighbours of
  // at least its height (overlappedTerrainBox), so that no seam between two boxes of one height
  // is an edge a sole can catch.
  if (s.terrain) {
    const ElevationMap& map = *s.terrain->map;
    const std::vector<TerrainBox> boxes = terrainBoxes(map, options.maxTerrainBoxes);
    if (boxes.size() > options.maxTerrainBoxes)
      throw InputError(s.terrain->file, "",
                       fmt::format("the simulated world would take more than {} boxes (one per "
                                   "rectangle of cells of one height): too many distinct heights",
                                   options.maxTerrainBoxes));
    const double r = map.resolution();
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const TerrainBox b = overlappedTerrainBox(map, boxes[i], options.terrainBoxOverlapCells);
      const double top = b.height;
      const double halfHeight = std::max(0.5 * (top - bottom), 1e-3);
      const Vec2 lo = map.origin() + r * Vec2(b.ix0, b.iy0);
      const Vec2 hi = map.origin() + r * Vec2(b.ix1, b.iy1);
      world.push_back(element(doc, "geom",
                              {{"name", fmt::format("terrain_{}", i)},
                               {"type", "box"},
                               {"pos", fmt::format("{} {} {}", 0.5 * (lo.x() + hi.x()),
                                                   0.5 * (lo.y() + hi.y()), top - halfHeight)},
                               {"size", fmt::format("{} {} {}", 0.5 * (hi.x() - lo.x()),
                                                    0.5 * (hi.y() - lo.y()), halfHeight)},
                               {"rgba", colourFor(top, lowest)},
                               {"group", "0"},
                               {"friction", friction}}));
    }
  }
  // Moving obstacles (the dynamic Maze, Sec. 4.5): mocap boxes of the same prism as a patch,
  // placed as at t = 0 (far below the world while absent); Simulation::updateMovingObstacles
  // moves them. They touch the robot (whose geoms have contype 2) but not the static world.
  for (std::size_t i = 0; i < s.movingObstacles.size(); ++i) {
    const MovingObstacle& o = s.movingObstacles[i];
    const Patch p = o.at(0.0);
    const double halfHeight = std::max(0.5 * (p.height - bottom), 1e-3);
    const double z = o.activeAt(0.0) ? p.height - halfHeight : hiddenObstacleZ(s, options);
    tinyxml2::XMLElement* body =
        element(doc, "body",
                {{"name", movingObstacleBodyName(i)},
                 {"mocap", "true"},
                 {"pos", fmt::format("{} {} {}", p.center.x(), p.center.y(), z)},
                 {"euler", fmt::format("0 0 {}", p.yaw)}});
    body->InsertEndChild(
        element(doc, "geom",
                {{"name", fmt::format("moving_obstacle_geom_{}", i)},
                 {"type", "box"},
                 {"size", fmt::format("{} {} {}", 0.5 * p.size.x(), 0.5 * p.size.y(), halfHeight)},
                 {"group", "0"},
                 {"contype", "0"},
                 {"conaffinity", "2"},
                 {"rgba", "0.8 0.35 0.2 1"},
                 {"friction", friction}}));
    world.push_back(body);
  }
  // The world first in the worldbody, in this order.
  tinyxml2::XMLNode* after = nullptr;
  for (tinyxml2::XMLNode* n : world)
    after =
        after == nullptr ? worldbody->InsertFirstChild(n) : worldbody->InsertAfterChild(after, n);

  // The world's textures and material, in an <asset> section of their own before the worldbody.
  tinyxml2::XMLElement* assets = doc.NewElement("asset");
  assets->InsertEndChild(element(doc, "texture",
                                 {{"name", "wos_grid"},
                                  {"type", "2d"},
                                  {"builtin", "checker"},
                                  {"rgb1", "0.42 0.45 0.5"},
                                  {"rgb2", "0.36 0.39 0.44"},
                                  {"width", "256"},
                                  {"height", "256"}}));
  assets->InsertEndChild(element(doc, "material",
                                 {{"name", "wos_ground"},
                                  {"texture", "wos_grid"},
                                  {"texrepeat", "8 8"},
                                  {"texuniform", "true"}}));
  assets->InsertEndChild(element(doc, "texture",
                                 {{"name", "wos_sky"},
                                  {"type", "skybox"},
                                  {"builtin", "gradient"},
                                  {"rgb1", "0.75 0.82 0.9"},
                                  {"rgb2", "0.95 0.97 1"},
                                  {"width", "256"},
                                  {"height", "256"}}));
  if (tinyxml2::XMLNode* before = worldbody->PreviousSibling())
    root->InsertAfterChild(before, assets);
  else
    root->InsertFirstChild(assets);

  return printXml(doc);
}

}  // namespace wos::sim
