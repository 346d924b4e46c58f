#include "base/memory_limit.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "base/error.hpp"
#include "base/resources.hpp"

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

std::int64_t parse_bytes(const std::string& option, const std::string& text) {
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  std::string unit(end ? end : "");
  if (!unit.empty() && (unit.back() == 'B' || unit.back() == 'b')) unit.pop_back();
  if (unit.size() == 2 && unit[1] == 'i') unit.pop_back();
  double scale = 1;
  if (unit.size() == 1) {
    const std::string units = "kmgt";
    const auto at = units.find(char(std::tolower(static_cast<unsigned char>(unit[0]))));
    if (at == std::string::npos) scale = 0;
    else scale = std::pow(1024.0, double(at + 1));
    unit.clear();
  }
  v *= scale;
  if (text.empty() || end == text.c_str() || !unit.empty() || scale == 0 || !std::isfinite(v) || v < 1 ||
      v >= 9.2e18 || v != std::floor(v))
    throw UsageError("option '--" + option + "': expected a positive number of bytes (e.g. 4G, 512M), got '" + text + "'");
  return std::int64_t(v);
}

void require_memory(double bytes, const std::string& what, const std::string& option) {
  const MemoryLimit lim = memory_limit();
  if (lim.bytes <= 0 || !(bytes > double(lim.bytes))) return;
  const std::string need = bytes < 9e18 ? human_bytes(std::int64_t(bytes)) : ([&] {
    std::ostringstream o;
    o << bytes << " bytes";
    return o.str();
  })();
  throw InputError(what + " needs about " + need + " of memory, more than the limit of " + human_bytes(lim.bytes) +
                   " (" + lim.source + "); " + option);
}

namespace {
std::string& stage_slot() {
  static std::string s;
  return s;
}
}  // namespace

void set_stage(const std::string& stage) { stage_slot() = stage; }
const std::string& current_stage() { return stage_slot(); }

}  // namespace fracfsi
