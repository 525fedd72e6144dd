#include "wos/terrain/elevation_map.hpp"

#include <stdexcept>
#include <utility>

namespace wos {

std::array<Vec2, 4> OrientedRect::corners() const {
  const Vec2 u(std::cos(yaw), std::sin(yaw));
  const Vec2 v(-u.y(), u.x());
  const Vec2 a = 0.5 * length * u, b = 0.5 * width * v;
  return {center - a - b, center + a - b, center + a + b, center - a + b};
}

bool OrientedRect::contains(const Vec2& p) const {
  const Vec2 d = p - center;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double lx = c * d.x() + s * d.y(), ly = -s * d.x() + c * d.y();
  constexpr double eps = 1e-12;
  return std::abs(lx) <= 0.5 * length + eps && std::abs(ly) <= 0.5 * width + eps;
}

Vec2 ElevationMap::cellCounts(const Bounds& b, double resolution) {
  const Vec2 origin(std::floor(b.min.x() / resolution + 1e-9) * resolution,
                    std::floor(b.min.y() / resolution + 1e-9) * resolution);
  return {std::max(1.0, std::ceil((b.max.x() - origin.x()) / resolution - 1e-9)),
          std::max(1.0, std::ceil((b.max.y() - origin.y()) / resolution - 1e-9))};
}

ElevationMap::ElevationMap(const Bounds& b, double resolution, float fill)
    : resolution_(resolution) {
  if (!(resolution > 0)) throw std::invalid_argument("ElevationMap: resolution must be > 0");
  const Vec2 n = cellCounts(b, resolution);
  if (!(n.x() * n.y() <= kMaxCells))  // also NaN
    throw std::invalid_argument("ElevationMap: more than 40 million cells");
  origin_ = Vec2(std::floor(b.min.x() / resolution + 1e-9) * resolution,
                 std::floor(b.min.y() / resolution + 1e-9) * resolution);
  nx_ = static_cast<int>(n.x());
  ny_ = static_cast<int>(n.y());
  elevation_ = Eigen::MatrixXf::Constant(nx_, ny_, fill);
}

std::vector<std::string> ElevationMap::layerNames() const {
  std::vector<std::string> names;
  for (const auto& [name, layer] : layers_) names.push_back(name);
  return names;
}

Bounds ElevationMap::bounds() const {
  return {origin_, origin_ + resolution_ * Vec2(nx_, ny_)};
}

Eigen::MatrixXf& ElevationMap::addLayer(const std::string& name, float fill) {
  if (name == kElevation) {
    elevation_.setConstant(fill);
    return elevation_;
  }
  auto& l = layers_[name];
  l = Eigen::MatrixXf::Constant(nx_, ny_, fill);
  return l;
}

bool ElevationMap::hasLayer(const std::string& name) const {
  return name == kElevation || layers_.count(name) > 0;
}

const Eigen::MatrixXf& ElevationMap::layer(const std::string& name) const {
  if (name == kElevation) return elevation_;
  auto it = layers_.find(name);
  if (it == layers_.end()) throw std::out_of_range("ElevationMap: no layer '" + name + "'");
  return it->second;
}

Eigen::MatrixXf& ElevationMap::layer(const std::string& name) {
  return const_cast<Eigen::MatrixXf&>(std::as_const(*this).layer(name));
}

bool ElevationMap::stripExtent(const std::array<Vec2, 4>& poly, double x0, double x1, double& ylo,
                               double& yhi) {
  ylo = std::numeric_limits<double>::infinity();
  yhi = -ylo;
  bool any = false;
  const auto take = [&](double y) {
    ylo = std::min(ylo, y);
    yhi = std::max(yhi, y);
    any = true;
  };
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    if (a.x() >= x0 && a.x() <= x1) take(a.y());
    const double dx = b.x() - a.x();
    if (std::abs(dx) < 1e-15) continue;
    for (double xs : {x0, x1}) {
      const double t = (xs - a.x()) / dx;
      if (t > 0.0 && t < 1.0) take(a.y() + t * (b.y() - a.y()));
    }
  }
  return any;
}

}  // namespace wos
