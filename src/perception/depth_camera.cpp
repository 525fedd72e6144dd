#include "wos/perception/depth_camera.hpp"

#include <cmath>

namespace wos::perception {

CameraIntrinsics CameraIntrinsics::fromVerticalFov(int width, int height, double fovy,
                                                   double minRange, double maxRange) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fy = 0.5 * height / std::tan(0.5 * fovy);
  k.fx = k.fy;
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  k.minRange = minRange;
  k.maxRange = maxRange;
  return k;
}

void applyDepthNoise(DepthImage& image, const StructuredLightNoise& noise, std::mt19937_64& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (float& d : image.depth) {
    if (!(std::isfinite(d) && d > 0.0f)) continue;
    d = static_cast<float>(d + noise.axialSigma(d) * gauss(rng));
  }
}

void depthToPointCloud(const DepthImage& image, const CameraIntrinsics& K, const CameraPose& pose,
                       const StructuredLightNoise& noise, PointCloud& out) {
  out.clear();
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  out.points.reserve(n);
  out.heightVariance.reserve(n);
  // The world z axis seen in the optical frame: height = r3 . p_c + t_z.
  const Eigen::Vector3d r3 = pose.rotation.row(2).transpose();
  for (int v = 0; v < image.height; ++v)
    for (int u = 0; u < image.width; ++u) {
      const float d = image.at(u, v);
      if (!(d >= K.minRange) || !(d <= K.maxRange)) continue;  // also rejects NaN
      const Eigen::Vector3d ray = K.ray(u, v);
      const Eigen::Vector3d pc = ray * d;
      const Vec3 pw = pose.rotation * pc + pose.translation;
      // Sensor covariance: axial noise along the ray direction (depth), lateral across it.
      const double sa = noise.axialSigma(d), sl = noise.lateralSigma(d);
      // The depth error dd moves the point by ray * dd; the lateral errors move it across the ray.
      // Height variance = sa^2 (r3 . ray)^2 + sl^2 (1 - (r3 . axis)^2), with |r3| = 1.
      const double alongRay = r3.dot(ray);
      const double cosAxis = r3.dot(ray.normalized());
      const double var = sa * sa * alongRay * alongRay + sl * sl * (1.0 - cosAxis * cosAxis);
      out.points.emplace_back(pw.cast<float>());
      out.heightVariance.push_back(static_cast<float>(var));
    }
}

}  // namespace wos::perception
