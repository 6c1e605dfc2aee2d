#include "alloc_hooks.h"

#include <cerrno>
#include <cstdint>

extern "C" {
void* __libc_malloc(size_t);
void __libc_free(void*);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
}

namespace {
thread_local bool t_counting = false;
thread_local long t_count = 0;
// A breakpoint on counted_allocation() shows who allocated (debugging aid).
__attribute__((noinline)) void counted_allocation() { asm volatile(""); }
inline void note() {
  if (t_counting) {
    ++t_count;
    counted_allocation();
  }
}
}  // namespace

namespace alloc_hooks {
void start() {
  t_count = 0;
  t_counting = true;
}
long stop() {
  t_counting = false;
  return t_count;
}
void* raw_malloc(size_t n) { return __libc_malloc(n); }
void raw_free(void* p) { __libc_free(p); }
}  // namespace alloc_hooks

// Under AddressSanitizer the process's malloc is ASan's, and ASan's
// interceptors (strdup, operator new, ...) hand out blocks that a glibc free
// would corrupt: the replacements are left out there and nothing is counted
// (scripts/sanitizers.sh leaves the counting tests out of the ASan tree).
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PLUMB_ALLOC_HOOKS_OFF 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define PLUMB_ALLOC_HOOKS_OFF 1
#endif

#ifndef PLUMB_ALLOC_HOOKS_OFF
extern "C" {
void* malloc(size_t n) {
  note();
  return __libc_malloc(n);
}
void free(void* p) { __libc_free(p); }
void* calloc(size_t a, size_t b) {
  note();
  return __libc_calloc(a, b);
}
void* realloc(void* p, size_t n) {
  note();
  return __libc_realloc(p, n);
}
void* memalign(size_t a, size_t n) {
  note();
  return __libc_memalign(a, n);
}
void* aligned_alloc(size_t a, size_t n) {
  note();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, size_t a, size_t n) {
  note();
  void* p = __libc_memalign(a, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif  // PLUMB_ALLOC_HOOKS_OFF
