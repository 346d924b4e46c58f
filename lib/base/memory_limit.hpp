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

// "4G", "512M", "100k", "1e9" (powers of 1024 for k/M/G/T, an optional trailing B or iB) -> bytes;
// UsageError naming --OPTION unless a positive whole number of bytes below 2^63.
std::int64_t parse_bytes(const std::string& option, const std::string& text);

// The check before an allocation sized from the input: InputError "WHAT needs about 28 GiB of
// memory, more than the limit of 3.1 GiB (MemAvailable); OPTION" when `bytes` exceeds
// memory_limit() (bytes may be a double: estimates overflow int64 for absurd inputs).
void require_memory(double bytes, const std::string& what, const std::string& option);

// The stage a run is in ("reading mesh.h5", "pass 3: refine"), named when std::bad_alloc escapes.
void set_stage(const std::string& stage);
const std::string& current_stage();

}  // namespace fracfsi
