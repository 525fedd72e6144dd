#include "wos/pipeline/run_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>

#include "wos/core/error.hpp"
#include "wos/core/output_file.hpp"
#include "wos/pipeline/walk_log.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/sim/mujoco_handles.hpp"
#include "wos/sim/offscreen_renderer.hpp"
#include "wos/viz/chart.hpp"
#include "wos/viz/figure.hpp"
#include "wos/viz/map_painter.hpp"

namespace wos::pipeline {

namespace {

nlohmann::json footstepJson(const Footstep& f) {
  return {{"foot", std::string(toString(f.foot))},
          {"x", f.position.x()},
          {"y", f.position.y()},
          {"z", f.position.z()},
          {"theta", f.theta}};
}

/// Pipes raw RGB frames into ffmpeg, which encodes an H.264 MP4.
class VideoWriter {
 public:
  VideoWriter(const std::string& path, int width, int height, double fps) {
    const std::string cmd = fmt::format(
        "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s {}x{} -r {} -i - -c:v libx264 "
        "-pix_fmt yuv420p -crf 23 '{}'",
        width, height, fps, path);
    pipe_ = popen(cmd.c_str(), "w");
  }
  ~VideoWriter() {
    if (pipe_ != nullptr) pclose(pipe_);
  }
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  bool ok() const { return pipe_ != nullptr; }
  void write(const std::vector<std::uint8_t>& rgb) {
    if (pipe_ != nullptr) std::fwrite(rgb.data(), 1, rgb.size(), pipe_);
  }
  /// Closes the pipe; true if ffmpeg exited with status 0.
  bool close() {
    if (pipe_ == nullptr) return false;
    const int status = pclose(pipe_);
    pipe_ = nullptr;
    return status == 0;
  }

 private:
  std::FILE* pipe_ = nullptr;
};

sim::CameraView followView(const WalkLoop& loop) {
  sim::CameraView v;
  v.lookAt = loop.simulation().basePosition() - Vec3(0.0, 0.0, 0.1);
  v.distance = 3.2;
  v.azimuth = 120.0;
  v.elevation = -22.0;
  return v;
}

void drawWalkPicture(const Scenario& s, const FootstepPlan& plan, const WalkLoop& loop,
                     const std::string& path) {
  // Top: the world from above with the planned and landed footsteps, the CoM and the ZMP.
  const ElevationMap map = buildElevationMap(s);
  viz::MapPainter p = viz::paintScenario(s, map);
  viz::FootStyle planned;
  planned.fillAlpha = 0.25;
  p.drawFootsteps(plan.footsteps, s.foot, false, planned);
  viz::FootStyle landed;
  landed.fillAlpha = 0.8;
  p.drawFootsteps(loop.outcome().landings, s.foot, false, landed);
  std::vector<Vec2> comRef, com;
  std::vector<double> t, zmpRefX, zmpRefY, zmpX, zmpY, left, right;
  for (const WalkLogRow& r : loop.log()) {
    comRef.push_back(r.comRef.head<2>());
    com.push_back(r.com.head<2>());
    t.push_back(r.t);
    zmpRefX.push_back(r.zmpRef.x());
    zmpRefY.push_back(r.zmpRef.y());
    zmpX.push_back(r.zmpMeasured.x());
    zmpY.push_back(r.zmpMeasured.y());
    left.push_back(r.leftForce);
    right.push_back(r.rightForce);
  }
  p.drawPolyline(comRef, viz::palette::kInk, 1.0);
  p.drawPolyline(com, viz::palette::kGoal, 1.5);
  p.setTitle(s.name + ": walked in MuJoCo");
  p.setSubtitle(
      "pale: planned footsteps; solid: measured touch-downs; black: CoM reference; "
      "magenta: CoM estimate");
  // Below: the measured ZMP (the loaded soles' centres of pressure from the contact forces)
  // against IS-MPC's ZMP reference, and the vertical ground reaction of each foot.
  viz::ChartOptions o;
  o.width = std::max(p.width(), 720);
  o.panelHeight = 150;
  viz::TimeSeriesChart chart(o);
  viz::Panel& x = chart.addPanel("ZMP x [m]");
  x.addSeries("ZMP reference", t, zmpRefX, viz::LineStyle::dashed(viz::palette::kInk));
  x.addSeries("measured ZMP (CoP)", t, zmpX, viz::LineStyle::solid(viz::palette::kGoal, 1.2));
  viz::Panel& y = chart.addPanel("ZMP y [m]");
  y.addSeries("ZMP reference", t, zmpRefY, viz::LineStyle::dashed(viz::palette::kInk));
  y.addSeries("measured ZMP (CoP)", t, zmpY, viz::LineStyle::solid(viz::palette::kGoal, 1.2));
  viz::Panel& f = chart.addPanel("vertical force [N]");
  f.addSeries("left foot", t, left, viz::LineStyle::solid(viz::palette::kLeftFoot, 1.2));
  f.addSeries("right foot", t, right, viz::LineStyle::solid(viz::palette::kRightFoot, 1.2));
  const double weight = loop.simulation().weight();
  f.addLevel(weight, "weight", viz::LineStyle::dashed(viz::palette::kInk, 1.0));
  f.addLevel(1.8 * weight, "1.8 x weight (limit)",
             viz::LineStyle::dashed(viz::palette::kObstacle, 1.0));
  chart.setCaption(
      "log.csv every 10 ms (forces are samples: WalkQuality's peaks are per physics step)");
  viz::Figure fig(viz::Figure::Layout::Column);
  fig.add(std::move(p));
  fig.add(std::move(chart));
  fig.save(path);
}

}  // namespace

RunOutputs::RunOutputs(const std::string& directory) : dir_(directory) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw InputError(directory, "", "cannot create the run directory: " + ec.message());
}

void RunOutputs::writeText(const std::string& name, const std::string& text) const {
  writeTextFile((dir_ / name).string(), text, "run directory");
}

void RunOutputs::writeWalk(const Scenario& scenario, const FootstepPlan& planned,
                           const WalkLoop& loop, const std::string& inputPlan) const {
  writeLogCsv(path("log.csv"), loop.log());
  writeFootstepsJson(path("footsteps.json"), planned.footsteps, loop.outcome().landings,
                     loop.outcome().trueLandings);
  std::error_code ec;
  const bool planIsInput =
      !inputPlan.empty() && std::filesystem::equivalent(inputPlan, dir_ / "plan.json", ec);
  if (!planIsInput) {
    nlohmann::json plan;
    plan["scenario"] = scenario.name;
    plan["footsteps"] = planning::footstepsToJson(planned);
    plan["steps"] = planning::stepsToJson(planned, 21);
    writeText("plan.json", plan.dump(1) + "\n");
  }
  writeWalkPicture(scenario, planned, loop, path("walk.png"));
}

void writeWalkPicture(const Scenario& s, const FootstepPlan& plan, const WalkLoop& loop,
                      const std::string& path) {
  drawWalkPicture(s, plan, loop, path);
}

void writeFootstepsJson(const std::string& path, const std::vector<Footstep>& planned,
                        const std::vector<Footstep>& landed,
                        const std::vector<Footstep>& trueLanded) {
  nlohmann::json steps;
  steps["planned"] = nlohmann::json::array();
  for (const Footstep& f : planned) steps["planned"].push_back(footstepJson(f));
  steps["landed"] = nlohmann::json::array();
  for (const Footstep& f : landed) steps["landed"].push_back(footstepJson(f));
  steps["landed_true"] = nlohmann::json::array();
  for (const Footstep& f : trueLanded) steps["landed_true"].push_back(footstepJson(f));
  writeTextFile(path, steps.dump(2) + "\n", "run directory");
}

void writeTrajectoryCsv(const std::string& path, const std::vector<std::string>& qposNames,
                        const std::vector<double>& rows) {
  const std::size_t width = 1 + qposNames.size();
  if (qposNames.empty() || rows.size() % width != 0)
    throw std::invalid_argument("trajectory.csv: rows do not match the qpos names");
  std::string text = "t";
  for (const std::string& n : qposNames) text += "," + n;
  text += "\n";
  for (std::size_t k = 0; k < rows.size(); k += width) {
    text += fmt::format("{:.3f}", rows[k]);
    for (std::size_t i = 1; i < width; ++i) text += fmt::format(",{:.6f}", rows[k + i]);
    text += "\n";
  }
  writeTextFile(path, text, "run directory");
}

struct WalkRecorder::Impl {
  std::filesystem::path dir;
  int trajectoryPeriod = 2;            // MPC steps between two rows of trajectory.csv
  std::vector<double> trajectory;      // rows of 1 + nq values: t, qpos
  Eigen::VectorXd q, v;                // scratch of getState
  std::vector<std::string> qposNames;  // trajectory.csv's header after "t"
  int snapshots = 0;
  double snapshotPeriod = 1.0;
  int snapshotIndex = 0;
  int framePeriod = 1;
  long mpcSteps = 0;
  std::unique_ptr<sim::OffscreenRenderer> renderer;
  std::unique_ptr<VideoWriter> video;
  std::vector<std::uint8_t> rgb;
};

WalkRecorder::WalkRecorder(const WalkLoop& loop, const std::filesystem::path& directory,
                           int snapshots, double snapshotPeriod, bool video, double videoFps)
    : impl_(std::make_unique<Impl>()) {
  impl_->dir = directory;
  impl_->snapshots = snapshots;
  impl_->snapshotPeriod = snapshotPeriod > 0.0 ? snapshotPeriod : 1.0;
  if (snapshots > 0 || video) {
    try {
      impl_->renderer = std::make_unique<sim::OffscreenRenderer>(loop.simulation().model());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "wos walk: no offscreen rendering (%s)\n", e.what());
    }
  }
  if (impl_->renderer && video) {
    impl_->video =
        std::make_unique<VideoWriter>((impl_->dir / "walk.mp4").string(), impl_->renderer->width(),
                                      impl_->renderer->height(), videoFps);
  }
  const double delta = loop.gaitGenerator().params().delta;
  impl_->framePeriod = std::max(1, static_cast<int>(std::lround(1.0 / (videoFps * delta))));
  // trajectory.csv: qpos at 50 Hz, room for the whole walk reserved now.
  const sim::Simulation& sim = loop.simulation();
  impl_->trajectoryPeriod = std::max(1, static_cast<int>(std::lround(kTrajectoryPeriod / delta)));
  impl_->qposNames = {"root_x", "root_y", "root_z", "root_qw", "root_qx", "root_qy", "root_qz"};
  for (const std::string& j : sim.layout().jointNames) impl_->qposNames.push_back(j);
  if (static_cast<int>(impl_->qposNames.size()) != sim.nq()) {  // not root + hinges: by index
    impl_->qposNames.clear();
    for (int i = 0; i < sim.nq(); ++i) impl_->qposNames.push_back(fmt::format("q{}", i));
  }
  const double rows = std::ceil(std::max(0.0, loop.endTime() - loop.time()) / kTrajectoryPeriod);
  impl_->trajectory.reserve(static_cast<std::size_t>(rows + 2) *
                            static_cast<std::size_t>(1 + sim.nq()));
  recordState(loop);
}

WalkRecorder::~WalkRecorder() = default;

void WalkRecorder::recordState(const WalkLoop& loop) {
  Impl& r = *impl_;
  loop.simulation().getState(r.q, r.v);
  r.trajectory.push_back(loop.time());
  r.trajectory.insert(r.trajectory.end(), r.q.data(), r.q.data() + r.q.size());
}

void WalkRecorder::afterMpcStep(const WalkLoop& loop) {
  Impl& r = *impl_;
  ++r.mpcSteps;
  if (r.mpcSteps % r.trajectoryPeriod == 0) recordState(loop);
  if (!r.renderer) return;
  const bool frame = r.video && r.mpcSteps % r.framePeriod == 0;
  const bool snapshot =
      r.snapshotIndex < r.snapshots && loop.time() >= (r.snapshotIndex + 0.5) * r.snapshotPeriod;
  if (!frame && !snapshot) return;
  r.renderer->render(loop.simulation().data(), followView(loop), r.rgb);
  if (frame) r.video->write(r.rgb);
  if (snapshot) {
    sim::writePng((r.dir / fmt::format("snapshot_{}.png", ++r.snapshotIndex)).string(), r.rgb,
                  r.renderer->width(), r.renderer->height());
  }
}

bool WalkRecorder::finish(const WalkLoop& loop) {
  Impl& r = *impl_;
  bool ok = true;
  writeTrajectoryCsv((r.dir / "trajectory.csv").string(), r.qposNames, r.trajectory);
  if (r.video) {
    ok = r.video->close();
    if (!ok) std::fprintf(stderr, "wos walk: ffmpeg failed\n");
    r.video.reset();
  }
  if (r.renderer && loop.outcome().fell) {
    r.renderer->render(loop.simulation().data(), followView(loop), r.rgb);
    sim::writePng((r.dir / "fall.png").string(), r.rgb, r.renderer->width(), r.renderer->height());
  }
  return ok;
}

}  // namespace wos::pipeline
