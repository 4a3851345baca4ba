#include "resident_memory.hpp"

#include <fstream>
#include <string>

namespace hfbench {
namespace {
std::size_t status_kib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(in, line))
    if (line.compare(0, k.size(), k) == 0) return std::stoull(line.substr(k.size())) * 1024;
  return 0;
}
}  // namespace

std::size_t resident_bytes() { return status_kib("VmRSS"); }
std::size_t peak_resident_bytes() { return status_kib("VmHWM"); }
bool reset_peak_resident() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

}  // namespace hfbench
