// libFuzzer target: map.json and its .npy layers (loadElevationMap). The first byte picks what
// the rest of the input is: even, the header (map.json) beside a valid 4 x 3 layer; odd, the
// layer file beside a valid header. Bad input may only ever be an InputError.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "wos/core/error.hpp"
#include "wos/terrain/map_io.hpp"

namespace {

namespace fs = std::filesystem;

// The two files live in a folder of the working directory (scripts/fuzz runs in build-fuzz/),
// one per process, removed when the fuzzer exits.
// (Never destroyed, so that the atexit handler may still read it.)
const fs::path& folder() {
  static const fs::path* const d = [] {
    const auto* p =
        new fs::path(fs::current_path() / ("fuzz_map_files_" + std::to_string(::getpid())));
    fs::create_directories(*p);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(folder(), ec);
    });
    return p;
  }();
  return *d;
}

void put(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

const char* kHeader =
    R"({"format": "wos-elevation-map", "version": 1, "resolution": 0.02, "origin": [0.0, 0.0],)"
    R"( "cells": [4, 3], "layers": {"elevation": "m.elevation.npy"}})";

std::string validLayer() {
  std::string h = "{'descr': '<f4', 'fortran_order': False, 'shape': (4, 3), }";
  h.append((64 - (10 + h.size() + 1) % 64) % 64, ' ');
  h.push_back('\n');
  std::string b("\x93NUMPY\x01\x00", 8);
  b.push_back(static_cast<char>(h.size() & 0xff));
  b.push_back(static_cast<char>(h.size() >> 8));
  return b + h + std::string(4 * 3 * 4, '\0');
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  const bool layer = (data[0] & 1) != 0;
  put(folder() / "m.json", layer ? std::string(kHeader) : rest);
  put(folder() / "m.elevation.npy", layer ? rest : validLayer());
  try {
    (void)wos::loadElevationMap((folder() / "m.json").string());
  } catch (const wos::InputError&) {
  }
  return 0;
}
