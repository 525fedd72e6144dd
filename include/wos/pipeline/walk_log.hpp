#pragma once
/// @file walk_log.hpp
/// The time series of a walk as CSV (RUN_DIR/log.csv): references and measurements per MPC step.

#include <string>
#include <vector>

#include "wos/pipeline/walk_loop.hpp"

namespace wos::pipeline {

/// The CSV header line of writeLogCsv (no newline).
std::string logCsvHeader();
/// Writes the log as CSV with a header; throws std::runtime_error if the file cannot be written.
void writeLogCsv(const std::string& path, const std::vector<WalkLogRow>& log);

}  // namespace wos::pipeline
