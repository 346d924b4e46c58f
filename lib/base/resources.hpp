// What a run cost: wall time since process start and peak resident memory.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace fracfsi {

double wall_seconds();              // seconds since the first call (tools call it at start)
// Seconds elapsed since t0 (steady clock): the timings of solvers and kernels.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// CPU seconds of the calling thread (CLOCK_THREAD_CPUTIME_ID): a rank's work without the waiting
// for a core on a loaded machine.
double thread_cpu_seconds();
std::int64_t peak_rss_bytes();      // getrusage(RUSAGE_SELF).ru_maxrss
std::string human_bytes(std::int64_t b);    // "12.3 MiB"
std::string iso8601_now();          // "2026-12-13T23:40:00Z"

}  // namespace fracfsi
