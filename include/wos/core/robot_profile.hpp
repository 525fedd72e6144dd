#pragma once
/// @file robot_profile.hpp
/// A robot profile: what wos must know about a humanoid that its model file does not say in a
/// way wos can read (which joint is the left knee, which geoms are the soles, where the camera
/// is, where the torque limits come from, the robot's own planner parameters). A YAML file
/// written beside the user's model, which stays untouched; schema in docs/robot.md, "Robot
/// profiles". A default-constructed profile describes the naming of the bundled hrp4like model,
/// which is also what a bare MJCF given to `--robot` is read with.

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace wos {

/// One foot: its collision geoms and the frame of its sole.
struct FootProfile {
  std::vector<std::string> geoms;  ///< the foot's collision geoms (at least one)
  std::string sole;                ///< site at the sole's centre, z along the sole's normal
  /// Sole size (length along the site's x, width along its y) [m]; when absent, the rectangle
  /// that bounds the geoms' boxes in the sole frame (RobotLayout).
  std::optional<std::array<double, 2>> size;
};

/// A site the profile adds to the model (so that a frame wos needs can be named without editing
/// the model file).
struct ProfileSite {
  std::string name;                                ///< the new site's name
  std::string body;                                ///< the model's body it is fixed to
  std::array<double, 3> pos{0.0, 0.0, 0.0};        ///< position in the body's frame [m]
  std::array<double, 4> quat{1.0, 0.0, 0.0, 0.0};  ///< orientation in the body's frame (w, x, y, z)
};

/// A camera the profile adds to the model (`camera:` given as a mapping), for a model without
/// one (a URDF cannot hold a camera): the on-line walk's depth camera. Its frame is MuJoCo's:
/// it looks along its -z, with +y up in the image.
struct ProfileCamera {
  std::string name;                                ///< the new camera's name
  std::string body;                                ///< the model's body it is fixed to
  std::array<double, 3> pos{0.0, 0.0, 0.0};        ///< position in the body's frame [m]
  std::array<double, 4> quat{1.0, 0.0, 0.0, 0.0};  ///< orientation in the body's frame (w, x, y, z)
  double verticalFov = 1.0122909661567112;         ///< vertical field of view [rad] (58 deg)
};

/// Joint servo gains per class of joint: {kp [N m/rad], kd [N m s/rad]}.
struct ServoGainSet {
  std::array<double, 2> legs{3000.0, 150.0};  ///< the leg roles' joints (hip, knee, ankle)
  std::array<double, 2> waist{1500.0, 60.0};  ///< the waist joints
  std::array<double, 2> other{1000.0, 30.0};  ///< every other joint (arms, neck)
};

/// A joint role on both sides: {left, right} joint names.
using JointPair = std::array<std::string, 2>;

/// Where the motors' torque (or speed) limits are read.
enum class LimitSource {
  Ctrlrange,   ///< the joint's actuator's symmetric ctrlrange (a torque motor) [N m]
  Forcerange,  ///< the actuator's forcerange (MuJoCo's actuatorfrcrange is converted to it)
  Numeric,     ///< speed only: the model's <numeric name="wos_speed_limit_JOINT"> [rad/s]
  Profile,     ///< the profile's own table (limits.torque_values / limits.speed_values)
  None,        ///< speed only: no limit
};

/// "ctrlrange", "forcerange", "numeric", "profile", "none".
std::string toString(LimitSource s);

/// What wos must know about a humanoid beyond its model file (docs/robot.md).
struct RobotProfile {
  std::string file;   ///< the profile's own file ("" : the built-in hrp4like naming)
  std::string model;  ///< the model file (MJCF), absolute or as given ("" : the bundled one)

  /// Sites added to the model's bodies before it is compiled (`sites:`), in file order.
  std::vector<ProfileSite> sites;

  std::string baseBody = "body";   ///< the floating base's body
  std::string baseJoint = "root";  ///< its free joint (the model's first joint)

  /// Feet, left (0) and right (1).
  std::array<FootProfile, 2> feet{FootProfile{{"l_foot"}, "l_sole_center", std::nullopt},
                                  FootProfile{{"r_foot"}, "r_sole_center", std::nullopt}};
  std::string pelvis = "pelvis";       ///< site of the waist frame
  std::string torso = "torso";         ///< site of the torso frame
  std::string head = "head_camera";    ///< site of the head frame (gaze control)
  std::string camera = "head_camera";  ///< the model's camera used as the depth camera
  /// The camera the profile adds (`camera:` as a mapping; then `camera` is its name), if any.
  std::optional<ProfileCamera> addedCamera;

  // Joint roles, {left, right}.
  JointPair hipYaw{"L_HIP_Y", "R_HIP_Y"};          ///< hip yaw joints
  JointPair hipRoll{"L_HIP_R", "R_HIP_R"};         ///< hip roll joints
  JointPair hipPitch{"L_HIP_P", "R_HIP_P"};        ///< hip pitch joints
  JointPair knee{"L_KNEE_P", "R_KNEE_P"};          ///< knee joints
  JointPair anklePitch{"L_ANKLE_P", "R_ANKLE_P"};  ///< ankle pitch joints
  JointPair ankleRoll{"L_ANKLE_R", "R_ANKLE_R"};   ///< ankle roll joints
  /// Shoulder roll joints: only held at the posture by the whole-body controller, not used for
  /// its tasks (docs/simulation.md, "Arms"); empty names: none.
  JointPair shoulderRoll{"L_SHOULDER_R", "R_SHOULDER_R"};
  std::vector<std::string> waist{"CHEST_P", "CHEST_Y"};  ///< waist (trunk) joints
  std::string neckYaw = "NECK_Y";    ///< neck yaw joint ("" : none; no gaze yaw)
  std::string neckPitch = "NECK_P";  ///< neck pitch joint ("" : none; no gaze pitch)

  /// The nominal posture: joint name and angle [rad]; joints not named stand at 0.
  std::vector<std::pair<std::string, double>> nominalPosture{
      {"L_HIP_P", -0.4},       {"R_HIP_P", -0.4},     {"L_KNEE_P", 0.8},   {"R_KNEE_P", 0.8},
      {"L_ANKLE_P", -0.4},     {"R_ANKLE_P", -0.4},   {"L_ELBOW_P", -0.5}, {"R_ELBOW_P", -0.5},
      {"L_SHOULDER_R", -0.08}, {"R_SHOULDER_R", 0.08}};

  /// The servo gains; absent (a profile without `servo_gains`): derived from the model by
  /// dynamic similarity with hrp4like's (sim::ServoGains::derived). Default: hrp4like's own.
  std::optional<ServoGainSet> servoGains = ServoGainSet{};

  LimitSource torqueLimits = LimitSource::Ctrlrange;  ///< ctrlrange, forcerange or profile
  LimitSource speedLimits = LimitSource::Numeric;     ///< numeric, profile or none
  /// With torqueLimits == Profile: every actuated joint's torque limit [N m].
  std::vector<std::pair<std::string, double>> torqueValues;
  /// With speedLimits == Profile: joint speed limits [rad/s] (joints not named: no limit).
  std::vector<std::pair<std::string, double>> speedValues;

  /// The robot's own planner parameters as YAML text with the keys of a planner parameter file
  /// (docs/planner.md), applied over the chosen parameter set ("" : none).
  std::string plannerYaml;
  /// r_b of the planner's body cylinder for this robot [m] (WalkRequest::bodyRadius).
  std::optional<double> bodyRadius;
  /// r_s of the planner's support body disc for this robot [m].
  std::optional<double> supportBodyRadius;

  /// Where errors about the robot point: the profile's file, or "robot model" for the built-in.
  std::string source() const { return file.empty() ? std::string("robot model") : file; }
  /// The field of the profile that names `name` as a role or frame ("" if none), for errors.
  std::string fieldNaming(const std::string& name) const;
  /// Every joint named by a role, with its field ("joints.knee[0]", ...).
  std::vector<std::pair<std::string, std::string>> namedJoints() const;
};

/// Reads a profile (YAML, strict: unknown keys, wrong types, NaN are InputErrors naming the file
/// and field). `model` is resolved against the profile's folder and must exist.
RobotProfile readRobotProfile(const std::string& path);

/// The same from the profile's text; `path` is where it is said to be (for errors and for
/// resolving `model`).
RobotProfile parseRobotProfile(const std::string& text, const std::string& path);

/// True if `path` names a profile (ends in .yaml or .yml) rather than a model file.
bool isRobotProfilePath(const std::string& path);

}  // namespace wos
