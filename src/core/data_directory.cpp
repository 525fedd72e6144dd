#include "wos/core/data_directory.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "wos/core/error.hpp"

namespace wos {

namespace fs = std::filesystem;

std::string dataDirectory() {
  if (const char* env = std::getenv("WOS_DATA_DIR"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "wos";
    if (fs::is_directory(installed / "scenarios", ec)) return installed.string();
  }
  return WOS_DEFAULT_DATA_DIR;
}

std::string resolveDataFile(const std::string& nameOrPath, const std::string& subdir,
                            const std::string& field, const std::string& what) {
  std::error_code ec;
  const fs::file_status st = fs::status(nameOrPath, ec);
  if (fs::exists(st) && !fs::is_directory(st)) return nameOrPath;
  // A bundled name wins over a folder of the same name (`wos walk rod -o rod`, then `wos plan
  // rod`).
  const std::string bundled = dataDirectory() + "/" + subdir + "/" + nameOrPath + ".yaml";
  if (nameOrPath.find('/') == std::string::npos && fs::is_regular_file(bundled, ec)) return bundled;
  if (fs::is_directory(st)) throw InputError(nameOrPath, field, "is a folder, not a file");
  throw InputError(
      nameOrPath, field,
      "no such file, nor a bundled " + what + " of that name (looked for " + bundled + ")");
}

}  // namespace wos
