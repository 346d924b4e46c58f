#include "io/provenance.hpp"

#include <ctime>

#include "base/resources.hpp"
#include "base/sha256.hpp"

namespace fracfsi {

std::string read_history(const std::string& path) {
  if (!h5::is_hdf5(path)) return "";
  try {
    auto f = h5::File::open_read(path);
    return f.has_attr("/", "history") ? f.attr_string("/", "history") : "";
  } catch (...) {
    return "";
  }
}

void write_provenance(h5::File& f, const Provenance& p) {
  f.set_attr("/", "fracfsi_version", std::string(FRACFSI_VERSION));
  f.set_attr("/", "tool", p.tool);
  f.set_attr("/", "command", p.command);
  const std::string now = iso8601_now();
  f.set_attr("/", "created", now);
  std::vector<std::string> sums;
  for (const auto& in : p.inputs) sums.push_back(sha256_file(in));
  f.set_attr("/", "inputs", p.inputs);
  f.set_attr("/", "inputs_sha256", sums);
  std::string hist = now + ": " + p.command;
  for (const auto& in : p.inputs) {
    const std::string h = read_history(in);
    if (!h.empty() && hist.find(h) == std::string::npos) hist += "\n" + h;
  }
  f.set_attr("/", "history", hist);
  if (!p.decisions.empty()) {
    std::vector<std::string> d;
    for (const auto& [k, v] : p.decisions) d.push_back(k + ": " + v);
    f.set_attr("/", "model_decisions", d);
  }
  f.set_attr("/", "wall_time_s", wall_seconds());
  f.set_attr("/", "peak_rss_bytes", std::int64_t(peak_rss_bytes()));
  f.set_attr("/", "hdf5_driver", f.driver());  // the writer: "sec2", or "mpio, N ranks" (docs/scale.md)
}

}  // namespace fracfsi
