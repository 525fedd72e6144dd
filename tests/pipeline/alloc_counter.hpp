#pragma once
// Counts calls of the global operator new (replaced in alloc_counter.cpp) to prove a loop
// allocates nothing.

namespace wos::testing {
// Number of global operator new calls so far in this process.
long allocationCount();
}  // namespace wos::testing
