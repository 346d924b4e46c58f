// libFuzzer target: arbitrary bytes into the gmsh .msh parser (ASCII and binary, MSH 2.2 and 4.1).
// A malformed input must end in fracfsi::InputError naming the input; anything else (a crash, a
// sanitizer report, another exception, a huge allocation) is a finding. Run: scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "base/error.hpp"
#include "io/gmsh_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string name = "fuzz.msh";
  try {
    const fracfsi::Mesh m = fracfsi::read_gmsh_bytes(std::string_view(reinterpret_cast<const char*>(data), size), name);
    // a mesh that was accepted must be self-consistent
    for (const auto* blocks : {&m.cells, &m.facets})
      for (const auto& b : *blocks)
        for (fracfsi::Index i = 0; i < b.conn.size(); ++i)
          if (b.conn.data()[i] < 0 || b.conn.data()[i] >= m.num_points()) std::abort();
    for (const auto& [region, ids] : m.regions)
      for (fracfsi::Index c : ids)
        if (c < 0 || c >= m.num_cells()) std::abort();
    for (const auto& [boundary, ids] : m.boundaries)
      for (fracfsi::Index f : ids)
        if (f < 0 || f >= m.num_facets()) std::abort();
  } catch (const fracfsi::InputError& e) {
    if (std::string_view(e.what()).substr(0, name.size() + 2) != name + ": ") {
      std::fprintf(stderr, "InputError without the file name: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
