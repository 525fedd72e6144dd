#include "wos/core/json_file.hpp"

#include "wos/core/error.hpp"
#include "wos/core/yaml_reader.hpp"

namespace wos {

nlohmann::json readJsonFile(const std::string& path) {
  const std::string text = readTextFile(path);  // a missing file or a folder, named as such
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace wos
