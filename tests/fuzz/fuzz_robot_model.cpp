// libFuzzer target: the robot model loader (sim::loadRobotModel: includes, asset paths, the
// conversions of newer MuJoCo attributes), the robot input wos reads today. The input is the main
// MJCF file; beside it are a valid part to include (part.xml) and a mesh file (meshes/m.obj), so
// that includes and asset paths are exercised too. Bad input may only ever be an InputError.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "wos/core/error.hpp"
#include "wos/sim/robot_model.hpp"

namespace {

namespace fs = std::filesystem;

// A folder of the working directory (scripts/fuzz runs in build-fuzz/), one per process, removed
// when the fuzzer exits. (Never destroyed, so that the atexit handler may still read it.)
const fs::path& folder() {
  static const fs::path* const d = [] {
    const auto* p =
        new fs::path(fs::current_path() / ("fuzz_robot_files_" + std::to_string(::getpid())));
    fs::create_directories(*p / "meshes");
    std::ofstream(*p / "part.xml") << "<mujoco><actuator><motor joint=\"j\" ctrlrange=\"-1 1\"/>"
                                      "</actuator></mujoco>\n";
    std::ofstream(*p / "meshes" / "m.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(folder(), ec);
    });
    return p;
  }();
  return *d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path model = folder() / "robot.xml";
  std::ofstream(model, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    (void)wos::sim::loadRobotModel(model.string());
  } catch (const wos::InputError&) {
  }
  return 0;
}
