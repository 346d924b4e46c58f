// The reference reader through the gmsh C++ API (gmsh_reader.hpp), in its own file so that only code
// that calls it links gmsh (the library fracfsi_io_gmsh, CMakeLists.txt).
#include <gmsh.h>

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "io/gmsh_raw.hpp"
#include "io/gmsh_reader.hpp"

namespace fracfsi {

using namespace gmsh_raw;

Mesh read_gmsh_with_api(const std::string& path) {
  read_file(path);  // gmsh::open reports a missing file only in its log
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  struct Session {
    Session() {
      gmsh::initialize(0, nullptr, false);
      gmsh::option::setNumber("General.Terminal", 0);
      gmsh::logger::start();
    }
    ~Session() {
      try {
        gmsh::logger::stop();
        gmsh::finalize();
      } catch (...) {
      }
    }
  };
  RawMesh raw;
  raw.merge_duplicates = true;  // gmsh keeps the per-group copies of MSH 2 files
  try {
    Session session;
    gmsh::open(path);
    std::string err;
    gmsh::logger::getLastError(err);
    if (!err.empty()) throw InputError(path + ": gmsh: " + err);

    std::vector<std::size_t> tags;
    std::vector<double> coord, param;
    gmsh::model::mesh::getNodes(tags, coord, param, -1, -1, false, false);
    if (coord.size() != 3 * tags.size()) throw InputError(path + ": gmsh: inconsistent node data");
    for (std::size_t i = 0; i < tags.size(); ++i) {
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(coord[3 * i + std::size_t(k)]))
          throw InputError(path + ": node " + std::to_string(tags[i]) + ": coordinate " + std::to_string(k + 1) +
                           " is not finite (NaN or Inf)");
      raw.node_tags.push_back(tags[i]);
      raw.node_pos.push_back(kNoPos);
    }
    raw.xyz = std::move(coord);

    gmsh::vectorpair groups;
    gmsh::model::getPhysicalGroups(groups);
    for (const auto& [d, t] : groups) {
      std::string n;
      gmsh::model::getPhysicalName(d, t, n);
      if (!n.empty()) raw.names[{d, t}] = n;
    }

    gmsh::vectorpair entities;
    gmsh::model::getEntities(entities);
    for (const auto& [d, t] : entities) {
      std::vector<int> phys;
      gmsh::model::getPhysicalGroupsForEntity(d, t, phys);
      const int group = raw.intern(std::move(phys));
      std::vector<int> types;
      std::vector<std::vector<std::size_t>> etags, ntags;
      gmsh::model::mesh::getElements(types, etags, ntags, d, t);
      for (std::size_t b = 0; b < types.size(); ++b) {
        const GmshType* type = gmsh_type(types[b]);
        if (!type || type->nodes == 0)
          throw InputError(path + ": unsupported gmsh element type " + std::to_string(types[b]));
        if (ntags[b].size() != etags[b].size() * std::size_t(type->nodes))
          throw InputError(path + ": gmsh: inconsistent element data");
        for (std::size_t e = 0; e < etags[b].size(); ++e) {
          raw.elems.push_back({etags[b][e], type->id, group, kNoPos, raw.conn.size()});
          raw.conn.insert(raw.conn.end(), ntags[b].begin() + std::ptrdiff_t(e * std::size_t(type->nodes)),
                          ntags[b].begin() + std::ptrdiff_t((e + 1) * std::size_t(type->nodes)));
        }
      }
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::string& s) {
    throw InputError(path + ": gmsh: " + s);
  } catch (const std::exception& e) {
    throw InputError(path + ": gmsh: " + e.what());
  }
  return assemble(raw, path, [](std::size_t) { return std::string(); });
}

}  // namespace fracfsi
