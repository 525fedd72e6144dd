#pragma once
/// @file mujoco_handles.hpp
/// RAII owners of MuJoCo's mjModel (constants, compiled once) and mjData (all mutable state and
/// scratch, allocated once), and loading a model from MJCF text held in memory (through MuJoCo's
/// virtual file system, so a scene generated from a scenario never touches the disk).

#include <memory>
#include <string>

// MuJoCo's model and data, opaque outside src/sim (only the sim module includes mujoco.h; these
// are the declarations of MuJoCo's own mjmodel.h and mjdata.h).
struct mjModel_;
struct mjData_;
/// MuJoCo's compiled model (constants), opaque outside the sim module.
typedef struct mjModel_ mjModel;  // NOLINT(modernize-use-using): MuJoCo's own declaration
/// MuJoCo's simulation state, opaque outside the sim module.
typedef struct mjData_ mjData;  // NOLINT(modernize-use-using)

namespace wos::sim {

/// Deletes an mjModel.
struct ModelDeleter {
  /// mj_deleteModel.
  void operator()(mjModel* m) const;
};
/// Deletes an mjData.
struct DataDeleter {
  /// mj_deleteData.
  void operator()(mjData* d) const;
};

/// Owner of an mjModel.
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
/// Owner of an mjData.
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Compiles MJCF text into a model; throws std::runtime_error with MuJoCo's message on failure.
/// `name` is the virtual file name used in MuJoCo's messages.
ModelPtr loadModelFromXml(const std::string& xml, const std::string& name = "scene.xml");
/// Allocates the data of `model`.
DataPtr makeData(const mjModel* model);

/// Reads a whole text file; throws wos::InputError if it cannot be read.
std::string readTextFile(const std::string& path);

/// The data directory: $WOS_DATA_DIR if set, else the source tree's data/ at build time.
std::string dataDirectory();
/// Path of the HRP-4-like robot's profile, data/robots/hrp4like.yaml (its model: hrp4like.xml).
std::string defaultRobotPath();
/// Path of the HRP-4-like robot's MJCF model, data/robots/hrp4like.xml.
std::string defaultRobotModelPath();

}  // namespace wos::sim
