// libFuzzer target: plan.json (JSON text -> FootstepPlan, validated). Bad input may only ever be
// an InputError (or a JSON syntax error, which the commands report as an InputError).
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "wos/core/error.hpp"
#include "wos/planning/plan_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(data, data + size);
  } catch (const nlohmann::json::exception&) {
    return 0;
  }
  try {
    const wos::FootstepPlan p = wos::planning::planFromJson(j, "fuzz.json");
    (void)p.validate();
  } catch (const wos::InputError&) {
  }
  return 0;
}
