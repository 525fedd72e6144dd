#pragma once
/// @file json_file.hpp
/// Reading a JSON file as every wos reader does (plan.json, map.json, a run's summary and
/// replans): one InputError naming the file for a missing file, a folder or bad JSON.

#include <nlohmann/json.hpp>

#include <string>

namespace wos {

/// The JSON document of the file `path`. Throws InputError naming `path` if it cannot be read
/// (missing, a folder) or is not valid JSON.
nlohmann::json readJsonFile(const std::string& path);

}  // namespace wos
