#pragma once
// Counts heap allocations made on the calling thread while armed (STYLE 12). Linked only into the
// tests that prove "no allocation": it replaces operator new/delete and malloc/calloc/realloc/
// free/aligned_alloc/posix_memalign for the whole test binary. Eigen, the standard library and
// everything else allocate through these, so nothing escapes the count. Under ASan or TSan, which
// own the allocator, it counts through the sanitizer's allocation hooks instead.
#include <cstdint>

namespace archangel::test {

class AllocationCounter {
 public:
  static void arm() noexcept;
  static void disarm() noexcept;
  [[nodiscard]] static std::uint64_t count() noexcept;  // allocations while armed, all threads
  static void reset() noexcept;
};

// Arms for a scope.
class CountAllocations {
 public:
  CountAllocations() noexcept { AllocationCounter::arm(); }
  ~CountAllocations() { AllocationCounter::disarm(); }
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
};

}  // namespace archangel::test
