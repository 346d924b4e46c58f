#include "io/temp_files.hpp"

#include <dirent.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <mutex>

#include "base/parallel.hpp"
#include "base/path.hpp"

namespace fracfsi {

namespace {

// Fixed storage the signal handler can read without allocating (async-signal-safe: unlink, raise).
constexpr int kSlots = 64;
constexpr int kPathMax = 4096;
char g_paths[kSlots][kPathMax];
volatile std::sig_atomic_t g_used[kSlots];
std::mutex g_mutex;

extern "C" void remove_temps_and_die(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i]) unlink(g_paths[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_handlers() {
  static bool done = false;
  if (done) return;
  done = true;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction sa {};
    sa.sa_handler = remove_temps_and_die;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, nullptr);
  }
}

std::string host_name() {
  char h[256] = {0};
  if (gethostname(h, sizeof h - 1) != 0 || !h[0]) return "localhost";
  for (char* c = h; *c; ++c)
    if (*c == '/' || *c == '.') *c = '_';  // one path component, no dots: the pid is the last field
  return h;
}


bool pid_alive(long pid) { return pid > 0 && (kill(pid_t(pid), 0) == 0 || errno != ESRCH); }

}  // namespace

std::string temp_suffix_for_this_process() {
  std::string s = ".tmp." + host_name() + "." + std::to_string(getpid());
  mpi_broadcast(s);
  return s;
}

std::string final_output_name(const std::string& path) {
  const auto at = path.rfind(".tmp.");
  if (at == std::string::npos) return path;
  const auto dot = path.rfind('.');
  if (dot <= at + 4 || dot + 1 == path.size()) return path;  // no ".HOST." between .tmp and the pid
  for (size_t i = dot + 1; i < path.size(); ++i)
    if (path[i] < '0' || path[i] > '9') return path;
  return path.substr(0, at);
}

void register_temp_file(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  install_handlers();
  if (path.size() >= size_t(kPathMax)) return;
  for (int i = 0; i < kSlots; ++i)
    if (!g_used[i]) {
      std::memcpy(g_paths[i], path.c_str(), path.size() + 1);
      g_used[i] = 1;
      return;
    }
}

void unregister_temp_file(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i] && path == g_paths[i]) g_used[i] = 0;
}

std::vector<std::string> remove_stale_temps(const std::vector<std::string>& names) {
  std::vector<std::string> removed;
  const std::string host = host_name();
  for (const auto& name : names) {
    const std::string dir = path_dir(name), prefix = path_base(name) + ".tmp." + host + ".";
    DIR* d = opendir(dir.c_str());
    if (!d) continue;
    while (dirent* e = readdir(d)) {
      const std::string f = e->d_name;
      if (f.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string pid = f.substr(prefix.size());
      if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      if (pid_alive(std::stol(pid))) continue;
      const std::string path = dir + "/" + f;
      if (std::remove(path.c_str()) == 0) removed.push_back(path);
    }
    closedir(d);
  }
  return removed;
}

}  // namespace fracfsi
