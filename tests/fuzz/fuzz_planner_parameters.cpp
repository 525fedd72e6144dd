// libFuzzer target: planner parameter files (`--params FILE`, YAML). Bad input may only ever be
// an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "wos/core/error.hpp"
#include "wos/planning/planner_parameters.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)wos::planning::parsePlannerParameters(text, "fuzz.yaml");
  } catch (const wos::InputError&) {
  }
  return 0;
}
