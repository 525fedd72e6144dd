// libFuzzer target: the scenario loader (YAML text -> Scenario, with its geometric checks).
// Bad input may only ever be an InputError (exit 1 with file, field and value); anything else
// escaping, a crash, a sanitizer report or a hang is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "wos/core/error.hpp"
#include "wos/terrain/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const wos::Scenario s = wos::parseScenario(text, "fuzz.yaml");
    (void)wos::buildElevationMap(s, 0.0);
  } catch (const wos::InputError&) {
  }
  return 0;
}
