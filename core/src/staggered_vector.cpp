#include "hydrofrac/core/staggered_vector.hpp"

#include <atomic>
#include <cstdint>
#include <new>

#include "hydrofrac/kernels/array_stagger.hpp"

namespace hf::detail {

namespace {
constexpr std::size_t large = 16384;  // bytes from which blocks are staggered
constexpr auto page = static_cast<std::size_t>(stagger_period);
constexpr auto step = static_cast<std::size_t>(stagger_step);
constexpr std::size_t slots = page / 64;  // distinct cache-line offsets (step is 9 lines)
constexpr std::size_t header = 64;        // room before the block for the raw pointer
std::atomic<unsigned> next_slot{0};
}  // namespace

void* staggered_allocate(std::size_t bytes) {
  if (bytes < large) return ::operator new(bytes);
  const std::size_t offset =
      (next_slot.fetch_add(1, std::memory_order_relaxed) % slots) * step % page;
  // raw .. raw + bytes + 2 page + header holds a block at offset (mod page) past raw + header.
  char* raw = static_cast<char*>(::operator new(bytes + 2 * page + header));
  const auto base = reinterpret_cast<std::uintptr_t>(raw) + header;
  const std::uintptr_t start = (base + page - 1) / page * page + offset;
  char* p = raw + (start - reinterpret_cast<std::uintptr_t>(raw));
  reinterpret_cast<void**>(p)[-1] = raw;
  return p;
}

void staggered_deallocate(void* p, std::size_t bytes) noexcept {
  if (bytes < large) {
    ::operator delete(p);
    return;
  }
  ::operator delete(static_cast<void**>(p)[-1]);
}

}  // namespace hf::detail
