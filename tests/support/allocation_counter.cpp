#include "allocation_counter.hpp"

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

// Interposing malloc is only sound where the real allocator can still be reached under
// another name (glibc's __libc_*) and where no sanitizer owns malloc.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || \
    __has_feature(thread_sanitizer)
#define NADC_TEST_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define NADC_TEST_SANITIZED 1
#endif
#if defined(__GLIBC__) && !defined(NADC_TEST_SANITIZED)
#define NADC_TEST_COUNT_MALLOC 1
#endif

#if NADC_TEST_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* ptr);
}
#endif

namespace {

std::atomic<bool> g_counting{false};
std::atomic<std::int64_t> g_new{0};
std::atomic<std::int64_t> g_malloc{0};
std::atomic<std::int64_t> g_free{0};

void countNew() {
  if (g_counting.load(std::memory_order_relaxed)) g_new.fetch_add(1, std::memory_order_relaxed);
}
#if NADC_TEST_COUNT_MALLOC  // (only the malloc family below counts through it)
void countMalloc() {
  if (g_counting.load(std::memory_order_relaxed)) g_malloc.fetch_add(1, std::memory_order_relaxed);
}
#endif
void countFree(void* ptr) {
  if (ptr != nullptr && g_counting.load(std::memory_order_relaxed))
    g_free.fetch_add(1, std::memory_order_relaxed);
}

// The allocator behind operator new, bypassing the counting malloc (one count per call).
void* rawAllocate(std::size_t size) {
#if NADC_TEST_COUNT_MALLOC
  return __libc_malloc(size == 0 ? 1 : size);
#else
  return std::malloc(size == 0 ? 1 : size);
#endif
}
void* rawAllocateAligned(std::size_t size, std::size_t alignment) {
  if (alignment < sizeof(void*)) alignment = sizeof(void*);
#if NADC_TEST_COUNT_MALLOC
  return __libc_memalign(alignment, size == 0 ? 1 : size);
#else
  // aligned_alloc needs a size that is a multiple of the alignment.
  const std::size_t rounded = ((size == 0 ? 1 : size) + alignment - 1) / alignment * alignment;
  return std::aligned_alloc(alignment, rounded);
#endif
}
void rawFree(void* ptr) {
#if NADC_TEST_COUNT_MALLOC
  __libc_free(ptr);
#else
  std::free(ptr);
#endif
}

void* newOrThrow(std::size_t size) {
  countNew();
  void* ptr = rawAllocate(size);
  if (ptr == nullptr) throw std::bad_alloc();
  return ptr;
}
void* newAlignedOrThrow(std::size_t size, std::align_val_t alignment) {
  countNew();
  void* ptr = rawAllocateAligned(size, static_cast<std::size_t>(alignment));
  if (ptr == nullptr) throw std::bad_alloc();
  return ptr;
}
void deleteAny(void* ptr) {
  countFree(ptr);
  rawFree(ptr);
}

}  // namespace

namespace nadc::test {

bool countsMalloc() {
#if NADC_TEST_COUNT_MALLOC
  return true;
#else
  return false;
#endif
}

AllocationGuard::AllocationGuard() {
  g_new.store(0);
  g_malloc.store(0);
  g_free.store(0);
  g_counting.store(true);
}

AllocationGuard::~AllocationGuard() { g_counting.store(false); }

AllocationCounts AllocationGuard::counts() const {
  return {g_new.load(), g_malloc.load(), g_free.load()};
}

}  // namespace nadc::test

// ---- Replacement global allocation functions ([new.delete], replaceable) ----

void* operator new(std::size_t size) { return newOrThrow(size); }
void* operator new[](std::size_t size) { return newOrThrow(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  countNew();
  return rawAllocate(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  countNew();
  return rawAllocate(size);
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return newAlignedOrThrow(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return newAlignedOrThrow(size, alignment);
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  countNew();
  return rawAllocateAligned(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  countNew();
  return rawAllocateAligned(size, static_cast<std::size_t>(alignment));
}

void operator delete(void* ptr) noexcept { deleteAny(ptr); }
void operator delete[](void* ptr) noexcept { deleteAny(ptr); }
void operator delete(void* ptr, std::size_t) noexcept { deleteAny(ptr); }
void operator delete[](void* ptr, std::size_t) noexcept { deleteAny(ptr); }
void operator delete(void* ptr, const std::nothrow_t&) noexcept { deleteAny(ptr); }
void operator delete[](void* ptr, const std::nothrow_t&) noexcept { deleteAny(ptr); }
void operator delete(void* ptr, std::align_val_t) noexcept { deleteAny(ptr); }
void operator delete[](void* ptr, std::align_val_t) noexcept { deleteAny(ptr); }
void operator delete(void* ptr, std::size_t, std::align_val_t) noexcept { deleteAny(ptr); }
void operator delete[](void* ptr, std::size_t, std::align_val_t) noexcept { deleteAny(ptr); }
void operator delete(void* ptr, std::align_val_t, const std::nothrow_t&) noexcept {
  deleteAny(ptr);
}
void operator delete[](void* ptr, std::align_val_t, const std::nothrow_t&) noexcept {
  deleteAny(ptr);
}

// ---- malloc interposition (glibc): the executable's definitions win over libc's ----
#if NADC_TEST_COUNT_MALLOC
extern "C" {

void* malloc(std::size_t size) noexcept {
  countMalloc();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  countMalloc();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  countMalloc();
  return __libc_realloc(ptr, size);
}
void free(void* ptr) noexcept {
  countFree(ptr);
  __libc_free(ptr);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  countMalloc();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  countMalloc();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  countMalloc();
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return 22;  // EINVAL
  void* ptr = __libc_memalign(alignment, size);
  if (ptr == nullptr) return 12;  // ENOMEM
  *out = ptr;
  return 0;
}

}  // extern "C"
#endif
