// std::vector whose large arrays start at staggered offsets modulo 4 KiB (why:
// hydrofrac/kernels/array_stagger.hpp). The stores whose arrays kernels stream side by side at
// the same index use it: the pressure grid, the solver's coefficients and the coupling's
// gradients. Large allocations otherwise all start 16 B past a page boundary (glibc's mmap).
#pragma once
#include <cstddef>
#include <vector>

namespace hf {

namespace detail {
// From 16 KiB up: the next of 64 offsets (576 B apart modulo 4 KiB, cache-line aligned) in
// turn; smaller blocks come from plain operator new. deallocate takes the same bytes.
void* staggered_allocate(std::size_t bytes);
void staggered_deallocate(void* p, std::size_t bytes) noexcept;
}  // namespace detail

template <class T>
struct StaggeredAllocator {
  using value_type = T;
  StaggeredAllocator() = default;
  template <class U>
  constexpr StaggeredAllocator(const StaggeredAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(detail::staggered_allocate(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { detail::staggered_deallocate(p, n * sizeof(T)); }
  template <class U>
  constexpr bool operator==(const StaggeredAllocator<U>&) const noexcept { return true; }
};

template <class T>
using staggered_vector = std::vector<T, StaggeredAllocator<T>>;

}  // namespace hf
