#pragma once
/// @file bench_walk.hpp
/// `wos bench walk` (walk campaigns over stored plans), a subcommand of `wos bench`.

#include <CLI/CLI.hpp>
#include <functional>

namespace wos::cli {

/// Adds the `walk` subcommand to `bench`; returns what runs it once it has been parsed.
std::function<int()> addBenchWalk(CLI::App& bench);

}  // namespace wos::cli
