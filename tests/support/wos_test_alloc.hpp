#pragma once
/// @file wos_test_alloc.hpp
/// Counts calls of the global operator new (replaced in wos_test_alloc.cpp) for tests that check
/// that a code path allocates nothing.

#include <atomic>
#include <cstddef>

namespace wos::test {

/// Number of global operator new calls since the program started.
std::size_t allocationCount();

/// Counts the allocations made while it lives.
class AllocationScope {
 public:
  /// Starts counting.
  AllocationScope() : start_(allocationCount()) {}
  /// Allocations since construction.
  std::size_t count() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace wos::test
