#pragma once
/// @file robot_model.hpp
/// Robot models as users have them (issue 14): an MJCF file with its meshes and textures in
/// folders beside it, <include>d parts, and attributes of MuJoCo versions newer than Debian's
/// 2.2.2. loadRobotModel makes of it one self-contained MJCF text that the rest of wos compiles
/// from memory (sceneXml, Simulation) wherever the working directory is.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wos/core/robot_profile.hpp"
#include "wos/core/types.hpp"

namespace wos::sim {

/// A robot as wos walks it: its self-contained MJCF text (loadRobotModel) and its profile (which
/// joint, site and geom is which). Implicitly made from a bare MJCF text, which then must follow
/// the bundled hrp4like model's naming (a default RobotProfile).
struct Robot {
  /// A model that follows the hrp4like naming.
  Robot(std::string xml) : mjcf(std::move(xml)) {}  // NOLINT(google-explicit-constructor)
  /// A model and its profile.
  Robot(std::string xml, RobotProfile p) : mjcf(std::move(xml)), profile(std::move(p)) {}
  /// A model that follows the hrp4like naming (MJCF text).
  Robot(const char* xml) : mjcf(xml) {}  // NOLINT(google-explicit-constructor)

  std::string mjcf;      ///< the self-contained MJCF text
  RobotProfile profile;  ///< its parts and limits
  /// Plausibility warnings found when it was read (readRobot; Simulation::sanityWarnings).
  std::vector<std::string> warnings;
  /// Its sole (RobotLayout::commonSole), as found when it was read (readRobot); absent for a
  /// Robot made from text alone (the walk then plans its swings with the scenario's foot).
  std::optional<FootGeometry> sole;
  /// Its size as a multiple of hrp4like's (Simulation::lengthScale), as found by readRobot.
  double lengthScale = 1.0;
};

/// What loadRobotModel changed in a model, for the user (one line each).
struct RobotModelNotes {
  std::vector<std::string> conversions;  ///< e.g. "autolimits: limited=\"true\" on 24 joints"
};

/// Reads the MJCF file `path` and returns it self-contained (docs/robot.md, "Loading a model"):
/// - every <include file="..."/> replaced by the children of the included file's <mujoco>
///   (MuJoCo's rule: the file relative to the main model's folder), recursively;
/// - every asset file (mesh, hfield, texture, skin) made an absolute path, from the main model's
///   folder and the compiler's meshdir / texturedir / assetdir (which are then removed);
/// - attributes of newer MuJoCo versions converted where the meaning is the same: the implicit
///   limits of MuJoCo >= 2.3.3 (compiler autolimits, default true): limited="true" on joints and
///   tendons with a range, ctrllimited / forcelimited on actuators with a ctrlrange / forcerange,
///   unless the model states them (on the element or in a default class) or sets
///   autolimits="false"; a joint's actuatorfrcrange becomes the forcerange of the actuators on
///   that joint (MuJoCo 2.2.2 clamps actuator forces per actuator).
/// Throws InputError naming the file (and the element or attribute) if it cannot be read, is not
/// XML, includes a missing file or itself, or refers to an asset file that does not exist.
std::string loadRobotModel(const std::string& path, RobotModelNotes* notes = nullptr);

/// A URDF robot as MJCF text (docs/robot.md, "URDF"): compiled by MuJoCo's own URDF import
/// (collision geometry only; STL and OBJ meshes, found from package://, relative or absolute
/// file names and handed to MuJoCo in a virtual file system), saved as MJCF, then given a free
/// joint `freeJointName` on its root link, one torque motor per revolute or continuous joint with
/// a <limit effort> (ctrlrange +-effort), a speed limit per <limit velocity> (the
/// wos_speed_limit_* numerics), and wos's geom group and collision classes; mesh files absolute.
/// Throws InputError naming the URDF and the link or joint.
std::string mjcfFromUrdf(const std::string& path, const std::string& freeJointName,
                         RobotModelNotes* notes = nullptr);

/// The self-contained MJCF `xml` with the profile's sites (RobotProfile::sites) and camera
/// (RobotProfile::addedCamera) added to their bodies, by editing the parsed XML tree (`xml`
/// unchanged if there are none). Throws InputError naming the profile and the field if a body is
/// missing (or named twice) or a site or camera of that name exists already.
std::string addProfileSites(const std::string& xml, const RobotProfile& profile);

}  // namespace wos::sim
