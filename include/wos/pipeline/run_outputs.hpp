#pragma once
/// @file run_outputs.hpp
/// The run directory of a walk, one unit for `wos walk` off-line (runWalk) and on-line
/// (runOnlineWalk) alike: summary.json (text from the caller), log.csv, footsteps.json and walk.png
/// of a finished loop (RunOutputs), and while the loop runs the offscreen snapshots, the MP4 and
/// fall.png (WalkRecorder).

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "wos/core/types.hpp"
#include "wos/pipeline/walk_loop.hpp"
#include "wos/terrain/scenario.hpp"

namespace wos::pipeline {

/// A run directory and the files of a finished walk in it.
class RunOutputs {
 public:
  /// Creates `directory` (and its parents) if needed; throws wos::InputError if it cannot.
  explicit RunOutputs(const std::string& directory);
  /// The directory.
  const std::filesystem::path& directory() const { return dir_; }
  /// The path of file `name` in it.
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  /// Writes `text` to file `name`; throws wos::InputError naming the file if it cannot.
  void writeText(const std::string& name, const std::string& text) const;
  /// log.csv, footsteps.json (`planned` against the loop's measured touch-downs), plan.json
  /// (`planned`'s footsteps and steps, as `wos walk --plan` reads them: a run that planned can be
  /// walked again) and walk.png of a finished (or fallen) loop in `scenario`'s world. plan.json is
  /// left as it is when it is `inputPlan`, the file the plan was read from (it holds the plan).
  void writeWalk(const Scenario& scenario, const FootstepPlan& planned, const WalkLoop& loop,
                 const std::string& inputPlan = {}) const;

 private:
  std::filesystem::path dir_;
};

/// Writes walk.png: the true map, the planned footsteps, the measured touch-downs, the CoM paths,
/// and below them the measured ZMP against IS-MPC's and each foot's vertical force.
void writeWalkPicture(const Scenario& s, const FootstepPlan& plan, const WalkLoop& loop,
                      const std::string& path);
/// Writes footsteps.json: {"planned": [...], "landed": [...], "landed_true": [...]} (the
/// controller's measured touch-downs, then the simulator's soles at the same instants, for
/// evaluation); throws InputError if it cannot.
void writeFootstepsJson(const std::string& path, const std::vector<Footstep>& planned,
                        const std::vector<Footstep>& landed,
                        const std::vector<Footstep>& trueLanded);

/// Writes trajectory.csv: a header "t,NAME..." (`qposNames`, one per qpos value) and one line per
/// row of `rows` (t [s], then the qpos values: positions [m], quaternions, joint angles [rad]).
void writeTrajectoryCsv(const std::string& path, const std::vector<std::string>& qposNames,
                        const std::vector<double>& rows);

/// What a loop records while it runs: the simulated robot's qpos every kTrajectoryPeriod
/// (trajectory.csv, what `wos view` poses the robot from), offscreen snapshots (snapshot_N.png
/// every `snapshotPeriod` [s] of simulated time, at most `snapshots`), an MP4 (walk.mp4 through
/// ffmpeg) and fall.png. Without an offscreen GL context it renders nothing and says so once on
/// stderr (trajectory.csv is still written).
class WalkRecorder {
 public:
  /// Opens the renderer (and ffmpeg if `video`) for `loop`'s model; writes into `directory`.
  WalkRecorder(const WalkLoop& loop, const std::filesystem::path& directory, int snapshots,
               double snapshotPeriod, bool video, double videoFps);
  /// Closes ffmpeg if still open.
  ~WalkRecorder();
  /// Not copyable.
  WalkRecorder(const WalkRecorder&) = delete;
  /// Not copyable.
  WalkRecorder& operator=(const WalkRecorder&) = delete;
  /// Called after every MPC step: renders a video frame or a snapshot when one is due.
  void afterMpcStep(const WalkLoop& loop);
  /// Writes trajectory.csv, closes the video and renders fall.png if the robot fell; false if
  /// ffmpeg failed.
  bool finish(const WalkLoop& loop);

  /// Period of trajectory.csv's rows [s] (50 Hz).
  static constexpr double kTrajectoryPeriod = 0.02;

 private:
  void recordState(const WalkLoop& loop);  // one row of trajectory.csv
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wos::pipeline
