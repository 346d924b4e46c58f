#include "base/memory_limit.hpp"

#include <fstream>
#include <sstream>

namespace fracfsi {

namespace {

MemoryLimit& user_limit() {
  static MemoryLimit l;
  return l;
}

std::int64_t mem_available() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  std::int64_t kb = 0;
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") return kb * 1024;
  return 0;
}

// cgroup v2 memory.max minus memory.current, else v1 limit minus usage; 0 when unlimited/absent.
std::int64_t cgroup_headroom(std::string& which) {
  auto read = [](const char* p, std::int64_t& v) {
    std::ifstream in(p);
    std::string s;
    if (!(in >> s) || s == "max") return false;
    std::istringstream(s) >> v;
    return v > 0;
  };
  std::int64_t lim = 0, used = 0;
  if (read("/sys/fs/cgroup/memory.max", lim)) {
    read("/sys/fs/cgroup/memory.current", used);
    which = "cgroup memory.max";
    return lim > used ? lim - used : 1;
  }
  if (read("/sys/fs/cgroup/memory/memory.limit_in_bytes", lim) && lim < (std::int64_t(1) << 60)) {
    read("/sys/fs/cgroup/memory/memory.usage_in_bytes", used);
    which = "cgroup memory.limit_in_bytes";
    return lim > used ? lim - used : 1;
  }
  return 0;
}

}  // namespace

void set_memory_limit(std::int64_t bytes, const std::string& source) { user_limit() = {bytes, source}; }

MemoryLimit memory_limit() {
  MemoryLimit best{mem_available(), "MemAvailable"};
  auto take = [&](std::int64_t b, const std::string& s) {
    if (b > 0 && (best.bytes == 0 || b < best.bytes)) best = {b, s};
  };
  std::string which;
  const std::int64_t cg = cgroup_headroom(which);
  take(cg, which);
  take(user_limit().bytes, user_limit().source);
  return best;
}

}  // namespace fracfsi
