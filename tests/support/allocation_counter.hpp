#pragma once
// Counts heap allocations around a call (Drake-style allocation test). Linking
// allocation_counter.cpp into an executable replaces its global operator new/delete with
// counting versions; on glibc without sanitizers it also interposes malloc/calloc/realloc/
// free/aligned allocation, which is where Eigen's dynamic temporaries come from.
#include <cstdint>

namespace nadc::test {

/// Allocations seen while a guard is alive.
struct AllocationCounts {
  std::int64_t operator_new{0};  ///< calls of any global operator new
  std::int64_t malloc{0};        ///< malloc-family calls not made by operator new
  std::int64_t frees{0};         ///< operator delete or free of a non-null pointer

  std::int64_t allocations() const { return operator_new + malloc; }
};

/// True when malloc-family calls are counted too (glibc, no sanitizer).
bool countsMalloc();

/// Counting is on from construction to destruction (guards do not nest).
class AllocationGuard {
 public:
  AllocationGuard();
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;

  /// What was counted so far.
  AllocationCounts counts() const;
};

}  // namespace nadc::test
