// Resident memory of this process from /proc/self (Linux): the current resident set, its
// peak since the last reset, and the reset itself (writing 5 to /proc/self/clear_refs).
#pragma once
#include <cstddef>

namespace hfbench {

std::size_t resident_bytes();       // VmRSS
std::size_t peak_resident_bytes();  // VmHWM
// Resets the peak to the current resident set; false if the kernel refuses.
bool reset_peak_resident();

}  // namespace hfbench
