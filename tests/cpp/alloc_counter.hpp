#pragma once
// Counts heap allocations made by this thread, so a test can prove that a call
// allocates nothing:
//
//   surfctl::test::AllocationCounter counter;   // starts counting
//   model.massMatrix(q, M);
//   EXPECT_EQ(counter.count(), 0u);
//
// It works by interposing malloc/calloc/realloc/aligned allocations for the whole
// test executable (alloc_counter.cpp), so it sees Eigen, KDL, ODE and operator new
// alike. Under AddressSanitizer the interposition is disabled (ASan owns malloc)
// and `available()` is false; tests then skip the assertion.
#include <cstddef>

namespace surfctl::test {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  std::size_t count() const;
  static bool available();

 private:
  std::size_t start_;
};

}  // namespace surfctl::test
