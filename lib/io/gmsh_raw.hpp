// What the hand-written MSH parser (gmsh_reader.cpp) and the reference reader through the gmsh API
// (gmsh_api_reader.cpp) share: the element types and the raw mesh before mapping. Internal to lib/io.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh.hpp"

namespace fracfsi::gmsh_raw {

struct GmshType {
  int id;
  const char* name;
  int dim;
  int order;
  int nodes;
};

// The gmsh type with this id, nullptr if unknown.
const GmshType* gmsh_type(long long id);

// ------------------------------------------------------------------------------------------------
// What both front ends (the hand-written parser and the gmsh API) produce, before mapping.
constexpr std::size_t kNoPos = std::numeric_limits<std::size_t>::max();

struct RawMesh {
  std::vector<std::uint64_t> node_tags;
  std::vector<double> xyz;            // 3 per node
  std::vector<std::size_t> node_pos;  // where the node was defined (error messages)
  struct Elem {
    std::uint64_t tag;
    int type;           // gmsh type id (known, fixed node count)
    int group;          // index into groups
    std::size_t pos;    // where the element was defined
    std::size_t first;  // offset into conn
  };
  std::vector<Elem> elems;
  std::vector<std::uint64_t> conn;           // node tags of all elements, concatenated
  std::vector<std::vector<int>> groups{{}};  // sorted physical tags; groups[0] = none
  std::map<std::vector<int>, int> group_ids{{{}, 0}};
  std::map<std::pair<int, int>, std::string> names;  // (dim, physical tag) -> name
  bool merge_duplicates = false;                     // MSH 2 writes an element once per physical group it is in

  int intern(std::vector<int> tags) {
    std::sort(tags.begin(), tags.end());
    tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
    auto [it, inserted] = group_ids.emplace(tags, int(groups.size()));
    if (inserted) groups.push_back(std::move(tags));
    return it->second;
  }
};

// "line 12: " / "byte 345: " / "" for an element or node position.
using Locator = std::function<std::string(std::size_t)>;

// The bytes of the .msh file at `path`; InputError naming it when it is missing or unreadable.
std::string read_file(const std::string& path);

// The fracfsi mesh of a raw mesh (renumbering, physical groups to regions, orientation); errors name `name`.
Mesh assemble(RawMesh& raw, const std::string& name, const Locator& where);

}  // namespace fracfsi::gmsh_raw
