#pragma once
/// @file replay.hpp
/// The interactive 3D replay of a run (`wos view`, issue 17): one self-contained HTML file that
/// opens from the file system with no server and fetches nothing. It holds the world as the
/// simulator built it, the robot's own geometry posed from the run's trajectory.csv (50 Hz), the
/// planned and executed footsteps, CoM, ZMP and moving box, the measured ground reaction forces
/// at the centres of pressure, the on-line map and the replans' plans, with the page's script
/// (data/viewer/) and three.js (Debian's libjs-three) inlined. docs/viewer.md describes it.

#include <nlohmann/json.hpp>

#include <string>

namespace wos::pipeline {

/// The replay data of the run directory `runDir` of `wos walk` (off-line or on-line): the JSON
/// document the page reads (docs/viewer.md). Throws InputError naming the file at fault if the
/// directory lacks summary.json, trajectory.csv or log.csv, or one of them is malformed.
nlohmann::json runReplayData(const std::string& runDir);

/// The replay data of a plan.json on its scenario (footsteps, swing paths, the tree if the plan
/// holds one and `withTree`); the robot stands at the start. Throws InputError on bad input.
nlohmann::json planReplayData(const std::string& planPath, const std::string& scenarioPath,
                              bool withTree);

/// The folder of three.min.js and examples/js/controls/OrbitControls.js: $WOS_THREE_DIR if set,
/// else Debian's /usr/share/javascript/three. Throws InputError if the files are not there.
std::string threeJsDirectory();

/// The replay page for `data`: data/viewer/replay.html with its style, its script, three.js and
/// the data inlined.
std::string replayHtml(const nlohmann::json& data);

}  // namespace wos::pipeline
