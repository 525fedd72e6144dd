#pragma once
/// @file bench_robustness.hpp
/// `wos bench robustness` (sweeps of walks: friction, contact stiffness, model error, sensing,
/// model variants, push impulse), a subcommand of `wos bench`.

#include <CLI/CLI.hpp>
#include <functional>

namespace wos::cli {

/// Adds the `robustness` subcommand to `bench`; returns what runs it once it has been parsed.
std::function<int()> addBenchRobustness(CLI::App& bench);

}  // namespace wos::cli
