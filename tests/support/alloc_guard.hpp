// Test support: counts every heap allocation made by the calling thread, so a test can prove
// that a steady-state loop never touches the heap.
#pragma once

#include <cstdint>

namespace kestrel::test {

// Allocations (new, new[], malloc, calloc, realloc, posix_memalign, aligned_alloc, memalign) made
// by this thread since it started.
std::uint64_t thread_allocation_count();

// Counts allocations between construction and the call to allocations().
class AllocationCounter {
  public:
    AllocationCounter() : start_(thread_allocation_count()) {}
    std::uint64_t allocations() const { return thread_allocation_count() - start_; }

  private:
    std::uint64_t start_;
};

// Fails the current test (a non-fatal gtest failure naming the scope) if anything allocates on
// this thread while the scope is alive.
class NoHeapScope {
  public:
    explicit NoHeapScope(const char* what = "NoHeapScope");
    ~NoHeapScope();
    NoHeapScope(const NoHeapScope&) = delete;
    NoHeapScope& operator=(const NoHeapScope&) = delete;
    std::uint64_t allocations() const { return counter_.allocations(); }

  private:
    const char* what_;
    AllocationCounter counter_;
};

}  // namespace kestrel::test
