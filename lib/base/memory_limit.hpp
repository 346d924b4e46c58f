// The memory a run may use: the smallest of MemAvailable (/proc/meminfo), the cgroup's memory.max
// (v2) or memory.limit_in_bytes (v1), and the setting of set_memory_limit (a tool's --max-memory).
// Used to refuse work whose estimated memory does not fit, before the kernel's OOM killer strikes.
#pragma once

#include <cstdint>
#include <string>

namespace fracfsi {

struct MemoryLimit {
  std::int64_t bytes = 0;   // 0: unknown (no limit could be read)
  std::string source;       // "MemAvailable", "cgroup memory.max", "--max-memory", ...
};

MemoryLimit memory_limit();
void set_memory_limit(std::int64_t bytes, const std::string& source);  // 0 clears

}  // namespace fracfsi
