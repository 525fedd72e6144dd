#pragma once
/// @file parallel_runs.hpp
/// What `wos bench plan` and `wos bench walk` share: independent runs on a few threads with a
/// progress bar on stderr.

#include <cstddef>
#include <functional>
#include <string>

namespace wos::cli {

/// The outcome of runInParallel.
struct ParallelOutcome {
  std::size_t successes = 0;  ///< runs for which `run` returned true
  std::string failure;        ///< the first exception's message, "" if none
};

/// Runs `run(k)` for every k in [0, count) on min(jobs, count) threads (at least one), each
/// taking the next k, and draws "[====    ] done/count <what>, <successes> <successLabel>, T s"
/// on stderr every 200 ms until all have ended. `run` returns true for a success; an exception
/// it throws is caught, and the first one's message, after `describe(k)` + ": " if `describe`
/// is given, is returned in `failure`. `run` must synchronise its own shared output.
ParallelOutcome runInParallel(std::size_t count, int jobs, const std::string& what,
                              const std::string& successLabel,
                              const std::function<bool(std::size_t)>& run,
                              const std::function<std::string(std::size_t)>& describe = {});

}  // namespace wos::cli
