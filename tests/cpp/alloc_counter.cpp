#include "alloc_counter.hpp"

#include <cstdlib>
#include <cstring>

// Counting is per thread and only while an AllocationCounter is alive on it.
namespace {
thread_local std::size_t t_allocations = 0;
thread_local int t_active = 0;
inline void note() {
  if (t_active > 0) ++t_allocations;
}
}  // namespace

#ifndef SURFCTL_SANITIZE
// glibc exports its allocator under __libc_* names; defining the public names in
// the executable interposes them for every library loaded into the process.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  note();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t n) {
  note();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  note();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  note();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
#endif

namespace surfctl::test {

AllocationCounter::AllocationCounter() : start_(t_allocations) { ++t_active; }
AllocationCounter::~AllocationCounter() { --t_active; }
std::size_t AllocationCounter::count() const { return t_allocations - start_; }
bool AllocationCounter::available() {
#ifdef SURFCTL_SANITIZE
  return false;
#else
  return true;
#endif
}

}  // namespace surfctl::test
