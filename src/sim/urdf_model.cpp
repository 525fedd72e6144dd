#include <mujoco/mujoco.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "wos/core/error.hpp"
#include "wos/core/yaml_reader.hpp"
#include "wos/sim/robot_model.hpp"
#include "xml_document.hpp"

namespace wos::sim {

namespace fs = std::filesystem;

namespace {

// The file a URDF mesh filename names: package://PKG/REST is looked for as REST and PKG/REST in
// the URDF's folder and each folder above it (a ROS package's share folder holds the URDF in
// urdf/ and the meshes in meshes/); a relative name is relative to the URDF's folder.
fs::path resolveMesh(const fs::path& urdfDir, const std::string& filename) {
  std::error_code ec;
  const std::string scheme = "package://";
  if (filename.rfind(scheme, 0) == 0) {
    const std::string rest = filename.substr(scheme.size());
    const std::size_t slash = rest.find('/');
    const std::string inPackage = slash == std::string::npos ? rest : rest.substr(slash + 1);
    for (fs::path dir = urdfDir; !dir.empty(); dir = dir.parent_path()) {
      for (const fs::path& candidate : {dir / inPackage, dir / rest})
        if (fs::is_regular_file(candidate, ec)) return candidate.lexically_normal();
      if (dir == dir.parent_path()) break;
    }
    return {};
  }
  if (filename.rfind("file://", 0) == 0) return fs::path(filename.substr(7));
  const fs::path p = fs::path(filename).is_absolute() ? fs::path(filename) : urdfDir / filename;
  return fs::is_regular_file(p, ec) ? p.lexically_normal() : fs::path();
}

struct UrdfJoint {
  std::string name;
  double effort = 0.0;    // [N m]
  double velocity = 0.0;  // [rad/s]
};

}  // namespace

std::string mjcfFromUrdf(const std::string& path, const std::string& freeJointName,
                         RobotModelNotes* notes) {
  const std::string text = readTextFile(path);
  tinyxml2::XMLDocument urdf;
  parseXml(urdf, text, path, "robot model");
  tinyxml2::XMLElement* robot = urdf.FirstChildElement("robot");
  if (robot == nullptr) throw InputError(path, "robot model", "no <robot> element (not URDF)");
  std::error_code ec;
  const fs::path urdfDir = fs::absolute(path, ec).parent_path();

  // Meshes: resolved here (MuJoCo's URDF import keeps only a mesh's file name), handed to MuJoCo
  // under their file names in a virtual file system.
  std::map<std::string, fs::path> meshes;  // file name -> file
  // Each link's collision geoms' names (MuJoCo's import drops them): the URDF's, else
  // LINK_collision_I.
  std::map<std::string, std::vector<std::string>> geomNames;
  for (tinyxml2::XMLElement* link = robot->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    const char* linkName = link->Attribute("name");
    if (linkName == nullptr) throw InputError(path, "link", "a link without a name");
    std::vector<std::string>& names = geomNames[linkName];
    for (tinyxml2::XMLElement* e = link->FirstChildElement("collision"); e != nullptr;
         e = e->NextSiblingElement("collision")) {
      const char* n = e->Attribute("name");
      names.push_back(n != nullptr && *n != '\0'
                          ? std::string(n)
                          : std::string(linkName) + "_collision_" + std::to_string(names.size()));
    }
  }
  for (tinyxml2::XMLElement* link = robot->FirstChildElement("link"); link != nullptr;
       link = link->NextSiblingElement("link")) {
    const char* linkName = link->Attribute("name");
    for (const char* part : {"collision", "visual"}) {
      for (tinyxml2::XMLElement* e = link->FirstChildElement(part); e != nullptr;
           e = e->NextSiblingElement(part)) {
        tinyxml2::XMLElement* geometry = e->FirstChildElement("geometry");
        tinyxml2::XMLElement* mesh = geometry ? geometry->FirstChildElement("mesh") : nullptr;
        if (mesh == nullptr) continue;
        const char* filename = mesh->Attribute("filename");
        const std::string field =
            std::string("link '") + (linkName ? linkName : "?") + "' " + part + " mesh";
        if (filename == nullptr) throw InputError(path, field, "a mesh without filename");
        const fs::path file = resolveMesh(urdfDir, filename);
        if (file.empty())
          throw InputError(path, field, "no such mesh file", std::string("'") + filename + "'");
        std::string ext = file.extension().string();
        for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (ext != ".stl" && ext != ".obj")
          throw InputError(path, field,
                           "MuJoCo 2.2.2 reads STL and OBJ meshes only: convert it (for "
                           "instance with assimp export)",
                           std::string("'") + filename + "'");
        const std::string name = file.filename().string();
        const auto [it, added] = meshes.emplace(name, file);
        if (!added && it->second != file)
          throw InputError(path, field,
                           "two different mesh files of the same name (" + it->second.string() +
                               "): MuJoCo's URDF import keeps only file names",
                           std::string("'") + filename + "'");
        mesh->SetAttribute("filename", name.c_str());
      }
    }
  }
  // The joints' limits: the motors' torque (effort) and speed (velocity) limits.
  std::vector<UrdfJoint> joints;
  for (tinyxml2::XMLElement* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    const char* type = j->Attribute("type");
    if (name == nullptr || type == nullptr)
      throw InputError(path, "joint", "a joint needs a name and a type");
    const std::string t = type;
    if (t == "fixed") continue;
    if (t != "revolute" && t != "continuous")
      throw InputError(path, std::string("joint '") + name + "'",
                       "only revolute and continuous joints can be driven (and fixed ones kept)",
                       "'" + t + "'");
    UrdfJoint u;
    u.name = name;
    if (const tinyxml2::XMLElement* limit = j->FirstChildElement("limit")) {
      u.effort = limit->DoubleAttribute("effort", 0.0);
      u.velocity = limit->DoubleAttribute("velocity", 0.0);
    }
    joints.push_back(u);
  }
  // Collision geometry only (the visual one would collide too).
  tinyxml2::XMLElement* mj = robot->FirstChildElement("mujoco");
  if (mj == nullptr) {
    mj = urdf.NewElement("mujoco");
    robot->InsertFirstChild(mj);
  }
  tinyxml2::XMLElement* compiler = mj->FirstChildElement("compiler");
  if (compiler == nullptr) {
    compiler = urdf.NewElement("compiler");
    mj->InsertEndChild(compiler);
  }
  compiler->SetAttribute("discardvisual", "true");
  compiler->SetAttribute("fusestatic", "false");  // one body per link: the geoms keep their link
  compiler->DeleteAttribute("meshdir");
  const std::string rewritten = printXml(urdf);

  // MuJoCo's own URDF import, from a virtual file system, then saved as MJCF.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const auto add = [&](const std::string& name, const std::string& data) {
    if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(data.size())) != 0)
      throw InputError(path, "robot model", "too many or too large files for MuJoCo's VFS", name);
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name.c_str())], data.data(), data.size());
  };
  add("robot.urdf", rewritten);
  for (const auto& [name, file] : meshes) add(name, readTextFile(file.string()));
  char error[1024] = {0};
  mjModel* m = mj_loadXML("robot.urdf", vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw InputError(path, "robot model", std::string("MuJoCo: ") + error);
  const std::string tmp =
      (fs::temp_directory_path() / ("wos-urdf-" + std::to_string(::getpid()) + "-" +
                                    std::to_string(reinterpret_cast<std::uintptr_t>(m)) + ".xml"))
          .string();
  const int saved = mj_saveLastXML(tmp.c_str(), m, error, sizeof error);
  mj_deleteModel(m);
  std::string xml;
  if (saved != 0) xml = readTextFile(tmp);
  fs::remove(tmp, ec);
  if (saved == 0) throw InputError(path, "robot model", std::string("MuJoCo: ") + error);

  // The MJCF, edited: meshes from their files, the floating base, the motors, the speed limits,
  // and the robot's geoms in wos's group and collision classes (docs/robot.md).
  tinyxml2::XMLDocument doc;
  parseXml(doc, xml, path, "robot model (MuJoCo's MJCF of it)");
  tinyxml2::XMLElement* root = doc.FirstChildElement("mujoco");
  tinyxml2::XMLElement* world = root ? root->FirstChildElement("worldbody") : nullptr;
  tinyxml2::XMLElement* base = world ? world->FirstChildElement("body") : nullptr;
  if (base == nullptr || base->NextSiblingElement("body") != nullptr)
    throw InputError(path, "robot model", "expected one root link");
  if (tinyxml2::XMLElement* assets = root->FirstChildElement("asset"))
    for (tinyxml2::XMLElement* a = assets->FirstChildElement("mesh"); a != nullptr;
         a = a->NextSiblingElement("mesh"))
      if (const char* file = a->Attribute("file"); file && meshes.count(file))
        a->SetAttribute("file", meshes.at(file).string().c_str());
  if (tinyxml2::XMLElement* c = root->FirstChildElement("compiler")) c->DeleteAttribute("meshdir");
  tinyxml2::XMLElement* free = doc.NewElement("freejoint");
  free->SetAttribute("name", freeJointName.c_str());
  base->InsertFirstChild(free);
  std::vector<tinyxml2::XMLElement*> stack{world};
  while (!stack.empty()) {
    tinyxml2::XMLElement* e = stack.back();
    stack.pop_back();
    const char* bodyName = e->Attribute("name");
    const auto names = bodyName != nullptr ? geomNames.find(bodyName) : geomNames.end();
    std::size_t g = 0;
    for (tinyxml2::XMLElement* c = e->FirstChildElement(); c != nullptr;
         c = c->NextSiblingElement()) {
      if (std::strcmp(c->Name(), "geom") == 0) {
        if (names != geomNames.end() && g < names->second.size())
          c->SetAttribute("name", names->second[g].c_str());
        ++g;
        c->SetAttribute("group", "1");
        c->SetAttribute("contype", "2");
        c->SetAttribute("conaffinity", "1");
        c->SetAttribute("condim", "3");
      }
      if (std::strcmp(c->Name(), "body") == 0) stack.push_back(c);
    }
  }
  tinyxml2::XMLElement* actuator = doc.NewElement("actuator");
  tinyxml2::XMLElement* custom = doc.NewElement("custom");
  int motors = 0, speeds = 0;
  for (const UrdfJoint& u : joints) {
    // Every joint gets its motor; without an effort limit it has no ctrlrange, and the torque
    // limit must come from the profile (limits.torque: profile), else the robot is refused
    // naming the actuator.
    tinyxml2::XMLElement* motor = doc.NewElement("motor");
    motor->SetAttribute("name", u.name.c_str());
    motor->SetAttribute("joint", u.name.c_str());
    if (u.effort > 0.0) {
      motor->SetAttribute("ctrllimited", "true");
      motor->SetAttribute("ctrlrange", xmlNumbers({-u.effort, u.effort}).c_str());
      ++motors;
    } else {
      motor->SetAttribute("ctrllimited", "false");
    }
    actuator->InsertEndChild(motor);
    if (u.velocity > 0.0) {
      tinyxml2::XMLElement* numeric = doc.NewElement("numeric");
      numeric->SetAttribute("name", ("wos_speed_limit_" + u.name).c_str());
      numeric->SetAttribute("data", xmlNumber(u.velocity).c_str());
      custom->InsertEndChild(numeric);
      ++speeds;
    }
  }
  if (!joints.empty()) root->InsertEndChild(actuator);
  if (speeds > 0) root->InsertEndChild(custom);
  if (notes != nullptr) {
    notes->conversions.push_back(
        "URDF imported by MuJoCo: free joint '" + freeJointName + "' on link '" +
        base->Attribute("name") + "', " + std::to_string(joints.size()) + " motors (" +
        std::to_string(motors) + " with <limit effort>), " + std::to_string(speeds) +
        " speed limits from <limit velocity>, " + std::to_string(meshes.size()) + " meshes");
  }
  return printXml(doc);
}

}  // namespace wos::sim
