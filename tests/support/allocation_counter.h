// Counts heap allocations (operator new and, on glibc, malloc) made between
// construction and Stop(). Only binaries that link the
// rcmik_allocation_counter object library replace the allocation functions.
#pragma once

namespace rcmik::testing {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  long Stop();  // stops counting, returns the count
};

// False where malloc cannot be interposed (non-glibc, AddressSanitizer):
// then only operator new is counted.
bool CountsMalloc();

}  // namespace rcmik::testing
