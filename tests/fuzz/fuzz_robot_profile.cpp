// libFuzzer target: robot profiles (`--robot PROFILE.yaml`). The profile is said to lie in the
// working directory, beside a model file the target writes there once (so that `model:` can
// resolve); bad input may only ever be an InputError.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "wos/core/error.hpp"
#include "wos/core/robot_profile.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool modelWritten = [] {
    std::ofstream("hrp4like.xml") << "<mujoco/>\n";
    return true;
  }();
  (void)modelWritten;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)wos::parseRobotProfile(text, "fuzz_profile.yaml");
  } catch (const wos::InputError&) {
  }
  return 0;
}
