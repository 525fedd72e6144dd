#include "parallel_runs.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

namespace wos::cli {

ParallelOutcome runInParallel(std::size_t count, int jobs, const std::string& what,
                              const std::string& successLabel,
                              const std::function<bool(std::size_t)>& run,
                              const std::function<std::string(std::size_t)>& describe) {
  std::atomic<std::size_t> next{0}, done{0}, ok{0};
  std::mutex failureMutex;
  ParallelOutcome outcome;
  const auto worker = [&]() {
    for (std::size_t k = next++; k < count; k = next++) {
      try {
        if (run(k)) ++ok;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(failureMutex);
        if (outcome.failure.empty())
          outcome.failure = (describe ? describe(k) + ": " : std::string()) + e.what();
      }
      ++done;
    }
  };
  const int n = std::max(1, std::min<int>(jobs, static_cast<int>(count)));
  std::vector<std::thread> pool;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) pool.emplace_back(worker);
  // On a terminal, a bar redrawn in place; into a log file, a line at each tenth of the runs.
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  std::size_t printedTenth = 0;
  bool printedAll = false;
  const auto report = [&](std::size_t d) {
    const int width = 30;
    const int fill = static_cast<int>(width * d / count);
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string line =
        fmt::format("[{}{}] {}/{} {}, {} {}, {:.0f} s", std::string(fill, '='),
                    std::string(width - fill, ' '), d, count, what, ok.load(), successLabel, el);
    if (terminal) {
      std::cerr << "\r" << line << std::flush;
    } else if (const std::size_t tenth = 10 * d / count;
               tenth > printedTenth || (d == count && !printedAll)) {
      printedTenth = tenth;
      printedAll = d == count;
      std::cerr << line << "\n";
    }
  };
  while (done.load() < count) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    report(done.load());
  }
  for (std::thread& t : pool) t.join();
  if (terminal)
    std::cerr << "\n";
  else if (count > 0)
    report(count);
  outcome.successes = ok.load();
  return outcome;
}

}  // namespace wos::cli
