// libFuzzer target: arbitrary bytes as a fracfsi .h5 mesh file. The reader must either return a
// validated mesh or throw InputError; anything else (crash, sanitizer report, other exception)
// is a bug. Bytes go through a file because the HDF5 reader opens paths.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <string>

#include "base/error.hpp"
#include "io/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/fracfsi-fuzz-h5-" + std::to_string(getpid()) + ".h5";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  try {
    fracfsi::Mesh m = fracfsi::read_mesh(path);
    (void)m;
  } catch (const fracfsi::InputError&) {
  }
  return 0;
}
