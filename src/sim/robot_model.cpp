#include "wos/sim/robot_model.hpp"

#include "xml_document.hpp"

#include <tinyxml2.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <numbers>
#include <set>
#include <string>

#include "wos/core/error.hpp"
#include "wos/core/yaml_reader.hpp"

namespace wos::sim {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxIncludeDepth = 16;

// Every element below `e` (not `e` itself), depth first.
void forEachElement(tinyxml2::XMLElement* e, const std::function<void(tinyxml2::XMLElement*)>& f) {
  for (tinyxml2::XMLElement* c = e->FirstChildElement(); c != nullptr;) {
    tinyxml2::XMLElement* next = c->NextSiblingElement();  // f may not remove c; its children ok
    f(c);
    forEachElement(c, f);
    c = next;
  }
}

bool insideDefault(const tinyxml2::XMLElement* e) {
  for (const tinyxml2::XMLNode* p = e->Parent(); p != nullptr; p = p->Parent()) {
    const tinyxml2::XMLElement* pe = p->ToElement();
    if (pe != nullptr && std::strcmp(pe->Name(), "default") == 0) return true;
  }
  return false;
}

struct Loader {
  fs::path mainFile, mainDir;
  std::string mainPath;  // as the user gave it, for errors
  bool changed = false;
  RobotModelNotes* notes = nullptr;

  void note(const std::string& text) {
    changed = true;
    if (notes != nullptr) notes->conversions.push_back(text);
  }

  // Replaces each <include file="..."/> below `root` by the children of that file's <mujoco>.
  void expandIncludes(tinyxml2::XMLDocument& doc, tinyxml2::XMLElement* root,
                      std::set<std::string>& chain, int depth) {
    std::vector<tinyxml2::XMLElement*> includes;
    forEachElement(root, [&](tinyxml2::XMLElement* e) {
      if (std::strcmp(e->Name(), "include") == 0) includes.push_back(e);
    });
    for (tinyxml2::XMLElement* inc : includes) {
      const char* name = inc->Attribute("file");
      if (name == nullptr) throw InputError(mainPath, "<include>", "has no file attribute");
      const fs::path p = fs::path(name).is_absolute() ? fs::path(name) : mainDir / name;
      const std::string key = p.lexically_normal().string();
      if (depth >= kMaxIncludeDepth || chain.count(key) != 0)
        throw InputError(mainPath, std::string("<include file=\"") + name + "\">",
                         "includes itself (or nests deeper than 16)");
      tinyxml2::XMLDocument part;
      const std::string text = readTextFile(key);  // names a missing file or a folder
      parseXml(part, text, key, "");
      tinyxml2::XMLElement* partRoot = part.FirstChildElement("mujoco");
      if (partRoot == nullptr) throw InputError(key, "", "no <mujoco> element to include");
      chain.insert(key);
      expandIncludes(part, partRoot, chain, depth + 1);
      chain.erase(key);
      // The included elements in their order where the <include> was.
      tinyxml2::XMLNode* parent = inc->Parent();
      tinyxml2::XMLNode* after = inc->PreviousSibling();
      for (const tinyxml2::XMLElement* c = partRoot->FirstChildElement(); c != nullptr;
           c = c->NextSiblingElement()) {
        tinyxml2::XMLNode* clone = c->DeepClone(&doc);
        if (after == nullptr)
          parent->InsertFirstChild(clone);
        else
          parent->InsertAfterChild(after, clone);
        after = clone;
      }
      parent->DeleteChild(inc);
      note(std::string("included ") + key);
    }
  }

  // Asset files as absolute paths: mesh, hfield and skin from meshdir, textures from texturedir
  // (either from assetdir when unset), all relative to the main model's folder.
  void absoluteAssets(tinyxml2::XMLElement* root) {
    std::string meshdir, texturedir, assetdir;
    forEachElement(root, [&](tinyxml2::XMLElement* e) {
      if (std::strcmp(e->Name(), "compiler") != 0) return;
      if (const char* v = e->Attribute("meshdir")) meshdir = v;
      if (const char* v = e->Attribute("texturedir")) texturedir = v;
      if (const char* v = e->Attribute("assetdir")) assetdir = v;
      for (const char* a : {"meshdir", "texturedir", "assetdir"}) {
        if (e->Attribute(a) != nullptr) {
          e->DeleteAttribute(a);
          changed = true;
        }
      }
    });
    if (meshdir.empty()) meshdir = assetdir;
    if (texturedir.empty()) texturedir = assetdir;
    int made = 0;
    forEachElement(root, [&](tinyxml2::XMLElement* e) {
      const std::string tag = e->Name();
      const bool mesh = tag == "mesh" || tag == "hfield" || tag == "skin";
      if (!mesh && tag != "texture") return;
      for (const char* attribute :
           {"file", "fileright", "fileleft", "fileup", "filedown", "filefront", "fileback"}) {
        const char* value = e->Attribute(attribute);
        if (value == nullptr || *value == '\0') continue;
        fs::path p(value);
        if (!p.is_absolute()) p = mainDir / (mesh ? meshdir : texturedir) / p;
        p = p.lexically_normal();
        std::error_code ec;
        if (!fs::is_regular_file(p, ec))
          throw InputError(mainPath, "<" + tag + " " + attribute + "=\"" + value + "\">",
                           "no such file", p.string());
        if (p.string() != value) {
          e->SetAttribute(attribute, p.string().c_str());
          ++made;
        }
      }
    });
    if (made > 0)
      note(std::to_string(made) + " asset file paths made absolute from " + mainDir.string());
  }

  // MuJoCo >= 2.3.3's implicit limits, and actuatorfrcrange, for MuJoCo 2.2.2.
  void convertLimits(tinyxml2::XMLElement* root) {
    bool autolimits = true;
    forEachElement(root, [&](tinyxml2::XMLElement* e) {
      if (std::strcmp(e->Name(), "compiler") != 0) return;
      if (const char* v = e->Attribute("autolimits")) {
        autolimits = std::strcmp(v, "false") != 0;
        e->DeleteAttribute("autolimits");
        changed = true;
      }
    });
    static const std::set<std::string> kActuators = {"general",  "motor",       "position",
                                                     "velocity", "intvelocity", "damper",
                                                     "cylinder", "muscle",      "adhesion"};
    // Whether a default class states `attribute` for elements named as `tags`.
    const auto statedInDefaults = [&](const std::set<std::string>& tags, const char* attribute) {
      bool stated = false;
      forEachElement(root, [&](tinyxml2::XMLElement* e) {
        if (tags.count(e->Name()) != 0 && insideDefault(e) && e->Attribute(attribute) != nullptr)
          stated = true;
      });
      return stated;
    };
    const auto limit = [&](const std::set<std::string>& tags, const char* range,
                           const char* limited, bool insideTendon) {
      if (statedInDefaults(tags, limited)) return 0;
      int n = 0;
      forEachElement(root, [&](tinyxml2::XMLElement* e) {
        if (tags.count(e->Name()) == 0 || e->Attribute(range) == nullptr ||
            e->Attribute(limited) != nullptr)
          return;
        if (insideTendon) {
          const tinyxml2::XMLElement* parent = e->Parent() ? e->Parent()->ToElement() : nullptr;
          if (parent == nullptr || std::strcmp(parent->Name(), "tendon") != 0) return;
        }
        e->SetAttribute(limited, "true");
        ++n;
      });
      return n;
    };
    if (autolimits) {
      const int joints = limit({"joint"}, "range", "limited", false);
      const int tendons = limit({"spatial", "fixed"}, "range", "limited", true);
      const int ctrl = limit(kActuators, "ctrlrange", "ctrllimited", false);
      const int force = limit(kActuators, "forcerange", "forcelimited", false);
      if (joints + tendons + ctrl + force > 0)
        note("autolimits (MuJoCo >= 2.3.3's implicit limits): limited on " +
             std::to_string(joints) + " joints and " + std::to_string(tendons) +
             " tendons, ctrllimited on " + std::to_string(ctrl) + " and forcelimited on " +
             std::to_string(force) + " actuators");
    }
    // A joint's actuatorfrcrange: the forcerange of each actuator on that joint.
    int moved = 0;
    forEachElement(root, [&](tinyxml2::XMLElement* e) {
      if (std::strcmp(e->Name(), "joint") != 0) return;
      const char* range = e->Attribute("actuatorfrcrange");
      if (range == nullptr) return;
      const std::string value = range;
      const char* name = e->Attribute("name");
      e->DeleteAttribute("actuatorfrcrange");
      e->DeleteAttribute("actuatorfrclimited");
      changed = true;
      if (insideDefault(e))
        throw InputError(mainPath, "<default><joint actuatorfrcrange>",
                         "not convertible for MuJoCo 2.2.2 (give it on each joint)");
      if (name == nullptr) return;
      forEachElement(root, [&](tinyxml2::XMLElement* a) {
        const char* joint = a->Attribute("joint");
        if (kActuators.count(a->Name()) == 0 || joint == nullptr || value.empty() ||
            std::strcmp(joint, name) != 0 || a->Attribute("forcerange") != nullptr)
          return;
        a->SetAttribute("forcerange", value.c_str());
        a->SetAttribute("forcelimited", "true");
        ++moved;
      });
    });
    if (moved > 0)
      note("actuatorfrcrange of joints moved to the forcerange of " + std::to_string(moved) +
           " actuators");
  }
};

}  // namespace

std::string loadRobotModel(const std::string& path, RobotModelNotes* notes) {
  const std::string text = readTextFile(path);
  tinyxml2::XMLDocument doc;
  parseXml(doc, text, path, "robot model");
  tinyxml2::XMLElement* root = doc.FirstChildElement("mujoco");
  if (root == nullptr) throw InputError(path, "robot model", "no <mujoco> element (not MJCF)");
  Loader loader;
  std::error_code ec;
  loader.mainFile = fs::absolute(path, ec).lexically_normal();
  loader.mainDir = loader.mainFile.parent_path();
  loader.mainPath = path;
  loader.notes = notes;
  std::set<std::string> chain{loader.mainFile.string()};
  loader.expandIncludes(doc, root, chain, 0);
  loader.absoluteAssets(root);
  loader.convertLimits(root);
  if (!loader.changed) return text;  // verbatim: MuJoCo's line numbers are the user's
  return printXml(doc);
}

namespace {

// The one body named `name` that an element the profile adds (at `field`) is fixed to; an
// InputError if the model (or a <site>/<camera> of the element's kind named `taken`) says no.
tinyxml2::XMLElement* hostBody(tinyxml2::XMLElement* root, const RobotProfile& profile,
                               const std::string& field, const std::string& body, const char* kind,
                               const std::string& taken) {
  tinyxml2::XMLElement* host = nullptr;
  bool clash = false;
  int bodies = 0;
  forEachElement(root, [&](tinyxml2::XMLElement* e) {
    const char* n = e->Attribute("name");
    if (n == nullptr || insideDefault(e)) return;
    if (std::string(e->Name()) == "body" && body == n) {
      host = e;
      ++bodies;
    }
    if (std::string(e->Name()) == kind && taken == n) clash = true;
  });
  if (clash)
    throw InputError(profile.file, field,
                     std::string("the model has a ") + kind + " of that name already",
                     "'" + taken + "'");
  if (host == nullptr)
    throw InputError(profile.file, field + ".body",
                     "the model (" + profile.model + ") has no body of that name",
                     "'" + body + "'");
  if (bodies > 1)
    throw InputError(profile.file, field + ".body", "the model has two bodies of that name",
                     "'" + body + "'");
  return host;
}

}  // namespace

std::string addProfileSites(const std::string& xml, const RobotProfile& profile) {
  if (profile.sites.empty() && !profile.addedCamera) return xml;
  tinyxml2::XMLDocument doc;
  parseXml(doc, xml, profile.model, "robot model");
  tinyxml2::XMLElement* root = doc.FirstChildElement("mujoco");
  if (root == nullptr) throw InputError(profile.model, "robot model", "no <mujoco> element");
  // Sites and cameras of a body may come in any order among its children in MJCF; at the end
  // is always valid.
  for (const ProfileSite& site : profile.sites) {
    tinyxml2::XMLElement* body =
        hostBody(root, profile, "sites." + site.name, site.body, "site", site.name);
    tinyxml2::XMLElement* e = doc.NewElement("site");
    e->SetAttribute("name", site.name.c_str());
    e->SetAttribute("pos", xmlNumbers(site.pos).c_str());
    e->SetAttribute("quat", xmlNumbers(site.quat).c_str());
    body->InsertEndChild(e);
  }
  if (const auto& cam = profile.addedCamera) {
    tinyxml2::XMLElement* body = hostBody(root, profile, "camera", cam->body, "camera", cam->name);
    tinyxml2::XMLElement* e = doc.NewElement("camera");
    e->SetAttribute("name", cam->name.c_str());
    e->SetAttribute("pos", xmlNumbers(cam->pos).c_str());
    e->SetAttribute("quat", xmlNumbers(cam->quat).c_str());
    // MJCF's fovy is in degrees, whatever the compiler's angle unit.
    e->SetAttribute("fovy", xmlNumber(cam->verticalFov * 180.0 / std::numbers::pi).c_str());
    body->InsertEndChild(e);
  }
  return printXml(doc);
}

}  // namespace wos::sim
