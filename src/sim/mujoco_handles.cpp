#include "wos/sim/mujoco_handles.hpp"

#include "wos/core/data_directory.hpp"
#include "wos/core/yaml_reader.hpp"

#include <mujoco/mujoco.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "wos/core/error.hpp"

namespace wos::sim {

void ModelDeleter::operator()(mjModel* m) const {
  mj_deleteModel(m);
}

void DataDeleter::operator()(mjData* d) const {
  mj_deleteData(d);
}

ModelPtr loadModelFromXml(const std::string& xml, const std::string& name) {
  // mjVFS holds fixed arrays of about 2 MB: keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot create virtual file " + name);
  }
  const int index = mj_findFileVFS(vfs.get(), name.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = {0};
  mjModel* m = mj_loadXML(name.c_str(), vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw std::runtime_error(std::string("MuJoCo: ") + name + ": " + error);
  return ModelPtr(m);
}

DataPtr makeData(const mjModel* model) {
  mjData* d = mj_makeData(model);
  if (d == nullptr) throw std::runtime_error("MuJoCo: mj_makeData failed");
  return DataPtr(d);
}

std::string readTextFile(const std::string& path) {
  return wos::readTextFile(path);  // core's: a folder or a missing file named as such
}

std::string dataDirectory() {
  return wos::dataDirectory();
}

std::string defaultRobotModelPath() {
  return dataDirectory() + "/robots/hrp4like.xml";
}

std::string defaultRobotPath() {
  return dataDirectory() + "/robots/hrp4like.yaml";
}

}  // namespace wos::sim
