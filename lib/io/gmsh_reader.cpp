#include "io/gmsh_reader.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <istream>
#include <iterator>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <type_traits>
#include <unordered_map>

#include "base/error.hpp"
#include "io/gmsh_raw.hpp"
#include "mesh/from_elements.hpp"

namespace fracfsi {

using namespace gmsh_raw;

namespace {

// ------------------------------------------------------------------------------------------------
// gmsh element types (numbering of the MSH format; names, dimensions, orders and node counts as
// reported by gmsh 4.8's getElementProperties). Types with a variable node count are listed with
// nodes = 0 so that the error can name them.
constexpr GmshType kGmshTypes[] = {
    {1, "Line 2", 1, 1, 2},
    {2, "Triangle 3", 2, 1, 3},
    {3, "Quadrilateral 4", 2, 1, 4},
    {4, "Tetrahedron 4", 3, 1, 4},
    {5, "Hexahedron 8", 3, 1, 8},
    {6, "Prism 6", 3, 1, 6},
    {7, "Pyramid 5", 3, 1, 5},
    {8, "Line 3", 1, 2, 3},
    {9, "Triangle 6", 2, 2, 6},
    {10, "Quadrilateral 9", 2, 2, 9},
    {11, "Tetrahedron 10", 3, 2, 10},
    {12, "Hexahedron 27", 3, 2, 27},
    {13, "Prism 18", 3, 2, 18},
    {14, "Pyramid 14", 3, 2, 14},
    {15, "Point", 0, 0, 1},
    {16, "Quadrilateral 8", 2, 2, 8},
    {17, "Hexahedron 20", 3, 2, 20},
    {18, "Prism 15", 3, 2, 15},
    {19, "Pyramid 13", 3, 2, 13},
    {20, "Triangle 9", 2, 3, 9},
    {21, "Triangle 10", 2, 3, 10},
    {22, "Triangle 12", 2, 4, 12},
    {23, "Triangle 15", 2, 4, 15},
    {24, "Triangle 15I", 2, 5, 15},
    {25, "Triangle 21", 2, 5, 21},
    {26, "Line 4", 1, 3, 4},
    {27, "Line 5", 1, 4, 5},
    {28, "Line 6", 1, 5, 6},
    {29, "Tetrahedron 20", 3, 3, 20},
    {30, "Tetrahedron 35", 3, 4, 35},
    {31, "Tetrahedron 56", 3, 5, 56},
    {32, "Tetrahedron 22", 3, 4, 22},
    {33, "Tetrahedron 28", 3, 5, 28},
    {34, "Polygon", 2, 1, 0},
    {35, "Polyhedron", 3, 1, 0},
    {36, "Quadrilateral 16", 2, 3, 16},
    {37, "Quadrilateral 25", 2, 4, 25},
    {38, "Quadrilateral 36", 2, 5, 36},
    {39, "Quadrilateral 12", 2, 3, 12},
    {40, "Quadrilateral 16I", 2, 4, 16},
    {41, "Quadrilateral 20", 2, 5, 20},
    {42, "Triangle 28", 2, 6, 28},
    {43, "Triangle 36", 2, 7, 36},
    {44, "Triangle 45", 2, 8, 45},
    {45, "Triangle 55", 2, 9, 55},
    {46, "Triangle 66", 2, 10, 66},
    {47, "Quadrilateral 49", 2, 6, 49},
    {48, "Quadrilateral 64", 2, 7, 64},
    {49, "Quadrilateral 81", 2, 8, 81},
    {50, "Quadrilateral 100", 2, 9, 100},
    {51, "Quadrilateral 121", 2, 10, 121},
    {52, "Triangle 18", 2, 6, 18},
    {53, "Triangle 21I", 2, 7, 21},
    {54, "Triangle 24", 2, 8, 24},
    {55, "Triangle 27", 2, 9, 27},
    {56, "Triangle 30", 2, 10, 30},
    {57, "Quadrilateral 24", 2, 6, 24},
    {58, "Quadrilateral 28", 2, 7, 28},
    {59, "Quadrilateral 32", 2, 8, 32},
    {60, "Quadrilateral 36I", 2, 9, 36},
    {61, "Quadrilateral 40", 2, 10, 40},
    {62, "Line 7", 1, 6, 7},
    {63, "Line 8", 1, 7, 8},
    {64, "Line 9", 1, 8, 9},
    {65, "Line 10", 1, 9, 10},
    {66, "Line 11", 1, 10, 11},
    {67, "Line Border", 1, 1, 0},
    {68, "Triangle Border", 2, 1, 0},
    {69, "Polygon Border", 2, 1, 0},
    {70, "Line C", 1, 1, 0},
    {71, "Tetrahedron 84", 3, 6, 84},
    {72, "Tetrahedron 120", 3, 7, 120},
    {73, "Tetrahedron 165", 3, 8, 165},
    {74, "Tetrahedron 220", 3, 9, 220},
    {75, "Tetrahedron 286", 3, 10, 286},
    {79, "Tetrahedron 34", 3, 6, 34},
    {80, "Tetrahedron 40", 3, 7, 40},
    {81, "Tetrahedron 46", 3, 8, 46},
    {82, "Tetrahedron 52", 3, 9, 52},
    {83, "Tetrahedron 58", 3, 10, 58},
    {84, "Line 1", 1, 0, 1},
    {85, "Triangle 1", 2, 0, 1},
    {86, "Quadrilateral 1", 2, 0, 1},
    {87, "Tetrahedron 1", 3, 0, 1},
    {88, "Hexahedron 1", 3, 0, 1},
    {89, "Prism 1", 3, 0, 1},
    {90, "Prism 40", 3, 3, 40},
    {91, "Prism 75", 3, 4, 75},
    {92, "Hexahedron 64", 3, 3, 64},
    {93, "Hexahedron 125", 3, 4, 125},
    {94, "Hexahedron 216", 3, 5, 216},
    {95, "Hexahedron 343", 3, 6, 343},
    {96, "Hexahedron 512", 3, 7, 512},
    {97, "Hexahedron 729", 3, 8, 729},
    {98, "Hexahedron 1000", 3, 9, 1000},
    {99, "Hexahedron 32", 3, 3, 32},
    {100, "Hexahedron 44", 3, 4, 44},
    {101, "Hexahedron 56", 3, 5, 56},
    {102, "Hexahedron 68", 3, 6, 68},
    {103, "Hexahedron 80", 3, 7, 80},
    {104, "Hexahedron 92", 3, 8, 92},
    {105, "Hexahedron 104", 3, 9, 104},
    {106, "Prism 126", 3, 5, 126},
    {107, "Prism 196", 3, 6, 196},
    {108, "Prism 288", 3, 7, 288},
    {109, "Prism 405", 3, 8, 405},
    {110, "Prism 550", 3, 9, 550},
    {111, "Prism 24", 3, 3, 24},
    {112, "Prism 33", 3, 4, 33},
    {113, "Prism 42", 3, 5, 42},
    {114, "Prism 51", 3, 6, 51},
    {115, "Prism 60", 3, 7, 60},
    {116, "Prism 69", 3, 8, 69},
    {117, "Prism 78", 3, 9, 78},
    {118, "Pyramid 30", 3, 3, 30},
    {119, "Pyramid 55", 3, 4, 55},
    {120, "Pyramid 91", 3, 5, 91},
    {121, "Pyramid 140", 3, 6, 140},
    {122, "Pyramid 204", 3, 7, 204},
    {123, "Pyramid 285", 3, 8, 285},
    {124, "Pyramid 385", 3, 9, 385},
    {125, "Pyramid 21", 3, 3, 21},
    {126, "Pyramid 29", 3, 4, 29},
    {127, "Pyramid 37", 3, 5, 37},
    {128, "Pyramid 45", 3, 6, 45},
    {129, "Pyramid 53", 3, 7, 53},
    {130, "Pyramid 61", 3, 8, 61},
    {131, "Pyramid 69", 3, 9, 69},
    {132, "Pyramid 1", 3, 0, 1},
    {133, "Point Xfem", 0, 1, 0},
    {134, "Line Xfem", 1, 1, 0},
    {135, "Triangle Xfem", 2, 1, 0},
    {136, "Tetrahedron Xfem", 3, 1, 0},
    {137, "Tetrahedron 16", 3, 3, 16},
    {138, "Trihedron 4", 2, 1, 4},
    {139, "Trihedron 0", 2, 1, 0},
    {140, "Line Mini", 1, 1, 0},
};

constexpr int kMaxGmshType = 140;

}  // namespace

const GmshType* gmsh_raw::gmsh_type(long long id) {
  struct Table {
    const GmshType* by_id[kMaxGmshType + 1] = {};
    Table() {
      for (const auto& t : kGmshTypes) by_id[t.id] = &t;
    }
  };
  static const Table table;  // immutable after construction (thread-safe static init)
  if (id < 1 || id > kMaxGmshType) return nullptr;
  return table.by_id[id];
}

namespace {

std::string describe_type(const GmshType& t) {
  return "gmsh element type " + std::to_string(t.id) + " (" + t.name + ", order " + std::to_string(t.order) + ")";
}

// The fracfsi cell type of a first-order gmsh type, if fracfsi reads it.
bool fracfsi_type(int gmsh_id, CellType& out) {
  switch (gmsh_id) {
    case 1: out = CellType::Line; return true;
    case 2: out = CellType::Triangle; return true;
    case 3: out = CellType::Quadrilateral; return true;
    case 4: out = CellType::Tetrahedron; return true;
    case 5: out = CellType::Hexahedron; return true;
    default: return false;
  }
}

// ------------------------------------------------------------------------------------------------

template <class W>
std::string text_of(const W& what) {
  if constexpr (std::is_invocable_v<const W&>)
    return what();
  else
    return std::string(what);
}

[[noreturn]] void fail(const std::string& name, const std::string& where, const std::string& what) {
  throw InputError(name + ": " + where + what);
}

// ------------------------------------------------------------------------------------------------
// Hand-written MSH parser over an in-memory buffer.
class Parser {
 public:
  Parser(std::string_view buf, const std::string& name) : b_(buf), name_(name) {}

  RawMesh parse();
  std::string where(std::size_t pos, bool binary) const;
  bool binary() const { return binary_; }

 private:
  std::string_view b_;
  const std::string& name_;
  std::size_t p_ = 0;
  int major_ = 0;         // 2 or 4
  bool binary_ = false;   // file type 1
  bool swap_ = false;     // binary data of the other endianness
  bool in_data_ = false;  // inside the binary data of a section

  // entities of MSH 4.1: (dim, tag) -> group; element blocks to resolve against them
  std::map<std::pair<int, int>, int> entities_;
  struct Block {
    int dim, tag;
    std::size_t first, count;
  };
  std::vector<Block> blocks_;

  [[noreturn]] void fail_at(std::size_t pos, const std::string& what) const { fail(name_, where(pos, in_data_), what); }
  [[noreturn]] void fail_here(const std::string& what) const { fail_at(p_, what); }
  std::size_t remaining() const { return b_.size() - p_; }
  // Position of the next item (after whitespace in text mode), for error messages.
  std::size_t here() {
    if (!in_data_) skip_ws();
    return p_;
  }
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
  static std::string show(std::string_view tok);

  // text layer
  void skip_ws() {
    while (p_ < b_.size() && is_space(b_[p_])) ++p_;
  }
  // `what` (the item expected) is a string or a callable returning one, built only on error.
  template <class W>
  std::string_view token(const W& what);
  template <class W>
  std::uint64_t text_uint(const W& what, std::uint64_t hi);
  template <class W>
  std::int64_t text_int(const W& what, std::int64_t lo, std::int64_t hi);
  template <class W>
  double text_real(const W& what);
  std::string quoted(const std::string& what);
  void end_line();  // the rest of the line must be blank; consumes the newline
  void expect(std::string_view tok);

  // binary layer
  template <class T, class W>
  T bin(const W& what);

  // numbers of the current mode (text, or binary inside binary data)
  template <class W>
  std::int64_t get_int(const W& what, std::int64_t lo, std::int64_t hi);  // int (4 bytes)
  template <class W>
  std::uint64_t get_size(const W& what, std::uint64_t hi);  // size_t
  template <class W>
  double get_real(const W& what);

  // A count of items that need at least `min_bytes` each must fit into the rest of the file.
  std::uint64_t cap(std::size_t min_bytes) const { return remaining() / std::max<std::size_t>(min_bytes, 1); }

  void begin_data();  // after a section header: binary data starts after the newline
  void end_data() { in_data_ = false; }

  void parse_format();
  void parse_names(RawMesh& m);
  void parse_entities(RawMesh& m);
  void parse_nodes4(RawMesh& m);
  void parse_elements4(RawMesh& m);
  void parse_nodes2(RawMesh& m);
  void parse_elements2(RawMesh& m);
  void skip_section(const std::string& name);
  const GmshType& element_type(std::int64_t id, std::size_t pos) const;
};

std::string Parser::show(std::string_view tok) {
  std::string s;
  for (std::size_t i = 0; i < tok.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(tok[i]);
    s += (c >= 32 && c < 127) ? char(c) : '?';
  }
  if (tok.size() > 40) s += "...";
  return "'" + s + "'";
}

std::string Parser::where(std::size_t pos, bool binary) const {
  if (pos == kNoPos) return "";
  pos = std::min(pos, b_.size());
  if (binary) return "byte " + std::to_string(pos) + ": ";
  const std::size_t line = 1 + std::size_t(std::count(b_.begin(), b_.begin() + std::ptrdiff_t(pos), '\n'));
  return "line " + std::to_string(line) + ": ";
}

template <class W>
std::string_view Parser::token(const W& what) {
  skip_ws();
  if (p_ >= b_.size()) fail_here("expected " + text_of(what) + ", got end of file (truncated file?)");
  const std::size_t start = here();
  while (p_ < b_.size() && !is_space(b_[p_])) ++p_;
  return b_.substr(start, p_ - start);
}

template <class W>
std::uint64_t Parser::text_uint(const W& what, std::uint64_t hi) {
  const std::string_view t = token(what);
  const std::size_t pos = p_ - t.size();
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && end == t.data() + t.size() && v > hi))
    fail_at(pos, "expected " + text_of(what) + " (at most " + std::to_string(hi) + "), got " + show(t));
  if (ec != std::errc() || end != t.data() + t.size())
    fail_at(pos, "expected " + text_of(what) + " (a non-negative integer), got " + show(t));
  return v;
}

template <class W>
std::int64_t Parser::text_int(const W& what, std::int64_t lo, std::int64_t hi) {
  const std::string_view t = token(what);
  const std::size_t pos = p_ - t.size();
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && end == t.data() + t.size() && (v < lo || v > hi)))
    fail_at(pos, "expected " + text_of(what) + " (an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "]), got " + show(t));
  if (ec != std::errc() || end != t.data() + t.size())
    fail_at(pos, "expected " + text_of(what) + " (an integer), got " + show(t));
  return v;
}

template <class W>
double Parser::text_real(const W& what) {
  const std::string_view t = token(what);
  const std::size_t pos = p_ - t.size();
  std::string_view s = t;
  if (s.size() > 1 && s[0] == '+' && (std::isdigit(static_cast<unsigned char>(s[1])) || s[1] == '.'))
    s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    fail_at(pos, "expected " + text_of(what) + " (a floating-point number), got " + show(t));
  return v;
}

std::string Parser::quoted(const std::string& what) {
  while (p_ < b_.size() && (b_[p_] == ' ' || b_[p_] == '\t')) ++p_;
  if (p_ >= b_.size() || b_[p_] != '"')
    fail_here("expected " + text_of(what) + " in double quotes, got " +
              (p_ >= b_.size() ? std::string("end of file") : show(b_.substr(p_, 20))));
  const std::size_t open = p_++;
  const std::size_t close = b_.find_first_of("\"\n", p_);
  if (close == std::string_view::npos || b_[close] != '"')
    fail_at(open, "expected " + text_of(what) + ": the closing '\"' is missing on this line");
  std::string s(b_.substr(p_, close - p_));
  p_ = close + 1;
  return s;
}

void Parser::end_line() {
  while (p_ < b_.size() && (b_[p_] == ' ' || b_[p_] == '\t' || b_[p_] == '\r')) ++p_;
  if (p_ >= b_.size()) fail_here("expected binary data on the next line, got end of file (truncated file?)");
  if (b_[p_] != '\n') fail_here("expected the end of the line, got " + show(b_.substr(p_, 20)));
  ++p_;
}

void Parser::expect(std::string_view want) {
  const std::string w(want);
  const std::string_view t = token("'" + w + "'");
  if (t != want) fail_at(p_ - t.size(), "expected '" + w + "', got " + show(t));
}

template <class T, class W>
T Parser::bin(const W& what) {
  if (remaining() < sizeof(T))
    fail_here("expected " + text_of(what) + " (" + std::to_string(sizeof(T)) +
              " bytes of binary data), got end of file (truncated file?)");
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, b_.data() + p_, sizeof(T));
  if (swap_) std::reverse(bytes, bytes + sizeof(T));
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  p_ += sizeof(T);
  return v;
}

template <class W>
std::int64_t Parser::get_int(const W& what, std::int64_t lo, std::int64_t hi) {
  if (!in_data_) return text_int(what, lo, hi);
  const std::size_t pos = here();
  const std::int64_t v = bin<std::int32_t>(what);
  if (v < lo || v > hi)
    fail_at(pos, "expected " + text_of(what) + " (an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "]), got " + std::to_string(v));
  return v;
}

template <class W>
std::uint64_t Parser::get_size(const W& what, std::uint64_t hi) {
  if (!in_data_) return text_uint(what, hi);
  const std::size_t pos = here();
  const std::uint64_t v = bin<std::uint64_t>(what);
  if (v > hi)
    fail_at(pos, "expected " + text_of(what) + " (at most " + std::to_string(hi) + "), got " + std::to_string(v));
  return v;
}

template <class W>
double Parser::get_real(const W& what) {
  if (!in_data_) return text_real(what);
  return bin<double>(what);
}

void Parser::begin_data() {
  if (!binary_) return;
  end_line();
  in_data_ = true;
}

const GmshType& Parser::element_type(std::int64_t id, std::size_t pos) const {
  const GmshType* t = gmsh_type(id);
  if (!t) fail_at(pos, "unknown element type " + std::to_string(id) + " (not a gmsh MSH element type)");
  if (t->nodes == 0)
    fail_at(pos, describe_type(*t) +
                     " has no fixed number of nodes; fracfsi reads first-order triangles, "
                     "quadrilaterals, tetrahedra and hexahedra only");
  return *t;
}

void Parser::parse_format() {
  const std::string_view v = token("the MSH version");
  const std::size_t vpos = p_ - v.size();
  if (v == "4.1") {
    major_ = 4;
  } else if (v == "2.2" || v == "2.1" || v == "2.0" || v == "2") {
    major_ = 2;
  } else {
    double num = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), num);
    if (ec != std::errc() || end != v.data() + v.size())
      fail_at(vpos, "expected the MSH version (4.1 or 2.2), got " + show(v));
    fail_at(vpos, "unsupported MSH version " + show(v) +
                      " (fracfsi reads MSH 4.1 and 2.2; re-export with "
                      "`gmsh IN -save -format msh41 -o OUT.msh`)");
  }
  binary_ = text_int("the file type (0 = ASCII, 1 = binary)", 0, 1) == 1;
  const std::size_t dpos = here();
  const std::int64_t data_size = text_int("the data size", 1, 64);
  if (binary_) {
    if (data_size != 8)
      fail_at(dpos, "binary MSH files with data size " + std::to_string(data_size) + " are not supported (expected 8)");
    end_line();
    in_data_ = true;
    const std::size_t opos = here();
    std::int32_t one = bin<std::int32_t>("the integer 1 (endianness check)");
    if (one != 1) {
      swap_ = true;
      p_ = opos;
      one = bin<std::int32_t>("the integer 1 (endianness check)");
      if (one != 1) {
        swap_ = false;
        fail_at(opos, "expected the binary integer 1 (endianness check) after the version line");
      }
    }
    in_data_ = false;
  }
  expect("$EndMeshFormat");
}

void Parser::parse_names(RawMesh& m) {
  const std::uint64_t n = text_uint("the number of physical names", cap(6));
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::size_t pos = here();
    const int dim = int(text_int("the dimension of a physical group", 0, 3));
    const int tag = int(text_int("a physical tag", std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
    std::string name = quoted("a physical name");
    if (!m.names.emplace(std::make_pair(dim, tag), std::move(name)).second)
      fail_at(pos,
              "physical group (dimension " + std::to_string(dim) + ", tag " + std::to_string(tag) + ") is named twice");
  }
}

void Parser::parse_entities(RawMesh& m) {
  begin_data();
  const std::size_t pt_bytes = binary_ ? 4 + 24 + 8 : 10;    // tag x y z numPhysicalTags
  const std::size_t ent_bytes = binary_ ? 4 + 48 + 16 : 18;  // tag box(6) numPhysicalTags numBounding
  std::uint64_t count[4];
  count[0] = get_size("the number of point entities", cap(pt_bytes));
  for (int d = 1; d < 4; ++d)
    count[d] = get_size("the number of entities of dimension " + std::to_string(d), cap(ent_bytes));
  const std::int64_t imin = std::numeric_limits<int>::min(), imax = std::numeric_limits<int>::max();
  const std::size_t int_bytes = binary_ ? 4 : 2;
  for (int d = 0; d < 4; ++d) {
    const std::string what = d == 0 ? "point" : d == 1 ? "curve" : d == 2 ? "surface" : "volume";
    for (std::uint64_t i = 0; i < count[d]; ++i) {
      const std::size_t pos = here();
      const int tag = int(get_int("the tag of a " + what + " entity", imin, imax));
      for (int k = 0; k < (d == 0 ? 3 : 6); ++k)
        get_real([&] { return "the bounding box of " + what + " " + std::to_string(tag); });
      const std::uint64_t nphys = get_size(
          [&] { return "the number of physical tags of " + what + " " + std::to_string(tag); }, cap(int_bytes));
      std::vector<int> phys;
      for (std::uint64_t k = 0; k < nphys; ++k)
        phys.push_back(
            int(get_int([&] { return "a physical tag of " + what + " " + std::to_string(tag); }, imin, imax)));
      if (d > 0) {
        const std::uint64_t nb = get_size(
            [&] { return "the number of bounding entities of " + what + " " + std::to_string(tag); }, cap(int_bytes));
        for (std::uint64_t k = 0; k < nb; ++k)
          get_int([&] { return "a bounding entity of " + what + " " + std::to_string(tag); }, imin, imax);
      }
      if (!entities_.emplace(std::make_pair(d, tag), m.intern(std::move(phys))).second)
        fail_at(pos, what + " entity " + std::to_string(tag) + " is defined twice");
    }
  }
  end_data();
}

void Parser::parse_nodes4(RawMesh& m) {
  begin_data();
  const std::size_t block_bytes = binary_ ? 12 + 8 : 8;
  const std::size_t node_bytes = binary_ ? 8 + 24 : 8;
  const std::uint64_t nblocks = get_size("the number of node blocks", cap(block_bytes));
  const std::uint64_t total = get_size("the number of nodes", cap(node_bytes));
  get_size("the smallest node tag", std::numeric_limits<std::uint64_t>::max());
  get_size("the largest node tag", std::numeric_limits<std::uint64_t>::max());
  m.node_tags.reserve(total);
  m.node_pos.reserve(total);
  m.xyz.reserve(3 * total);
  const std::int64_t imin = std::numeric_limits<int>::min(), imax = std::numeric_limits<int>::max();
  std::uint64_t seen = 0;
  for (std::uint64_t b = 0; b < nblocks; ++b) {
    const int edim = int(get_int("the entity dimension of a node block", 0, 3));
    get_int("the entity tag of a node block", imin, imax);
    const int parametric = int(get_int("the parametric flag of a node block (0 or 1)", 0, 1));
    const std::uint64_t n =
        get_size("the number of nodes in the block (the header announces " + std::to_string(total) + " nodes in all)",
                 total - seen);
    const std::size_t first = m.node_tags.size();
    for (std::uint64_t i = 0; i < n; ++i) {
      m.node_pos.push_back(here());
      m.node_tags.push_back(get_size("a node tag", std::numeric_limits<std::uint64_t>::max()));
    }
    const int extra = parametric ? edim : 0;
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::uint64_t tag = m.node_tags[first + i];
      for (int k = 0; k < 3; ++k) {
        const std::size_t pos = here();
        const double x =
            get_real([&] { return "coordinate " + std::to_string(k + 1) + " of node " + std::to_string(tag); });
        if (!std::isfinite(x))
          fail_at(pos, "node " + std::to_string(tag) + ": coordinate " + std::to_string(k + 1) +
                           " is not finite (NaN or Inf)");
        m.xyz.push_back(x);
      }
      for (int k = 0; k < extra; ++k)
        get_real([&] { return "a parametric coordinate of node " + std::to_string(tag); });
    }
    seen += n;
  }
  if (seen != total)
    fail_here("the $Nodes header announces " + std::to_string(total) + " nodes, the blocks hold " +
              std::to_string(seen));
  end_data();
}

void Parser::parse_elements4(RawMesh& m) {
  begin_data();
  const std::size_t block_bytes = binary_ ? 12 + 8 : 8;
  const std::size_t elem_bytes = binary_ ? 16 : 4;
  const std::uint64_t nblocks = get_size("the number of element blocks", cap(block_bytes));
  const std::uint64_t total = get_size("the number of elements", cap(elem_bytes));
  get_size("the smallest element tag", std::numeric_limits<std::uint64_t>::max());
  get_size("the largest element tag", std::numeric_limits<std::uint64_t>::max());
  m.elems.reserve(total);
  const std::int64_t imin = std::numeric_limits<int>::min(), imax = std::numeric_limits<int>::max();
  const std::size_t size_bytes = binary_ ? 8 : 2;
  std::uint64_t seen = 0;
  for (std::uint64_t b = 0; b < nblocks; ++b) {
    const std::size_t bpos = here();
    const int edim = int(get_int("the entity dimension of an element block", 0, 3));
    const int etag = int(get_int("the entity tag of an element block", imin, imax));
    const std::size_t tpos = here();
    const GmshType& type = element_type(get_int("the element type of an element block", imin, imax), tpos);
    if (type.dim != edim)
      fail_at(bpos, "element block of entity dimension " + std::to_string(edim) + " holds " + describe_type(type) +
                        " of dimension " + std::to_string(type.dim));
    const std::uint64_t n = get_size(
        "the number of elements in the block (the header announces " + std::to_string(total) + " elements in all)",
        total - seen);
    if (n > cap(size_bytes * std::size_t(1 + type.nodes)))
      fail_at(tpos, "the block announces " + std::to_string(n) + " elements of " + std::to_string(type.nodes) +
                        " nodes, more than the rest of the file can hold");
    blocks_.push_back({edim, etag, m.elems.size(), std::size_t(n)});
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::size_t pos = here();
      const std::uint64_t tag = get_size("an element tag", std::numeric_limits<std::uint64_t>::max());
      m.elems.push_back({tag, type.id, 0, pos, m.conn.size()});
      for (int k = 0; k < type.nodes; ++k)
        m.conn.push_back(
            get_size([&] { return "node " + std::to_string(k + 1) + " of element " + std::to_string(tag); },
                     std::numeric_limits<std::uint64_t>::max()));
    }
    seen += n;
  }
  if (seen != total)
    fail_here("the $Elements header announces " + std::to_string(total) + " elements, the blocks hold " +
              std::to_string(seen));
  end_data();
}

void Parser::parse_nodes2(RawMesh& m) {
  const std::uint64_t n = text_uint("the number of nodes", cap(binary_ ? 28 : 8));
  begin_data();
  m.node_tags.reserve(n);
  m.node_pos.reserve(n);
  m.xyz.reserve(3 * n);
  for (std::uint64_t i = 0; i < n; ++i) {
    m.node_pos.push_back(here());
    const std::uint64_t tag = in_data_ ? std::uint64_t(get_int("a node tag", 0, std::numeric_limits<int>::max()))
                                       : text_uint("a node tag", std::numeric_limits<std::uint64_t>::max());
    m.node_tags.push_back(tag);
    for (int k = 0; k < 3; ++k) {
      const std::size_t pos = here();
      const double x =
          get_real([&] { return "coordinate " + std::to_string(k + 1) + " of node " + std::to_string(tag); });
      if (!std::isfinite(x))
        fail_at(pos, "node " + std::to_string(tag) + ": coordinate " + std::to_string(k + 1) +
                         " is not finite (NaN or Inf)");
      m.xyz.push_back(x);
    }
  }
  end_data();
}

void Parser::parse_elements2(RawMesh& m) {
  const std::uint64_t n = text_uint("the number of elements", cap(binary_ ? 12 : 8));
  begin_data();
  m.merge_duplicates = true;
  m.elems.reserve(n);
  const std::int64_t imin = std::numeric_limits<int>::min(), imax = std::numeric_limits<int>::max();
  const std::size_t int_bytes = binary_ ? 4 : 2;
  std::vector<int> tags;
  int last_phys = 0, last_group = 0;  // elements come in runs of one physical group
  auto add = [&](std::uint64_t tag, const GmshType& type, std::size_t pos) {
    const int phys = tags.empty() ? 0 : tags[0];  // tags: physical, elementary, partitions...
    if (phys != last_phys) {
      last_phys = phys;
      last_group = phys != 0 ? m.intern({phys}) : 0;
    }
    m.elems.push_back({tag, type.id, last_group, pos, m.conn.size()});
    for (int k = 0; k < type.nodes; ++k) {
      auto what = [&] { return "node " + std::to_string(k + 1) + " of element " + std::to_string(tag); };
      m.conn.push_back(in_data_ ? std::uint64_t(get_int(what, 0, imax))
                                : text_uint(what, std::numeric_limits<std::uint64_t>::max()));
    }
  };
  if (!binary_) {
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::size_t pos = here();
      const std::uint64_t tag = text_uint("an element tag", std::numeric_limits<std::uint64_t>::max());
      const std::size_t tpos = here();
      const GmshType& type =
          element_type(text_int([&] { return "the type of element " + std::to_string(tag); }, imin, imax), tpos);
      const std::uint64_t ntags =
          text_uint([&] { return "the number of tags of element " + std::to_string(tag); }, cap(int_bytes));
      tags.clear();
      for (std::uint64_t k = 0; k < ntags; ++k)
        tags.push_back(int(text_int([&] { return "a tag of element " + std::to_string(tag); }, imin, imax)));
      add(tag, type, pos);
    }
  } else {
    std::uint64_t seen = 0;
    while (seen < n) {
      const std::size_t tpos = here();
      const GmshType& type = element_type(get_int("the element type of an element group", imin, imax), tpos);
      const std::uint64_t follow = std::uint64_t(
          get_int([&] { return "the number of elements in the group (" + std::to_string(n - seen) + " remain)"; }, 0,
                  std::int64_t(std::min<std::uint64_t>(n - seen, std::uint64_t(imax)))));
      const std::uint64_t ntags = std::uint64_t(get_int("the number of tags per element", 0, imax));
      if (follow > cap(4 * (1 + ntags + std::size_t(type.nodes))))
        fail_at(tpos, "the element group announces " + std::to_string(follow) +
                          " elements, more than the rest of the file can hold");
      for (std::uint64_t e = 0; e < follow; ++e) {
        const std::size_t pos = here();
        const std::uint64_t tag = std::uint64_t(get_int("an element tag", 0, imax));
        tags.clear();
        for (std::uint64_t k = 0; k < ntags; ++k)
          tags.push_back(int(get_int([&] { return "a tag of element " + std::to_string(tag); }, imin, imax)));
        add(tag, type, pos);
      }
      seen += follow;
      if (follow == 0 && seen < n) fail_at(tpos, "empty element group (no progress)");
    }
  }
  end_data();
}

void Parser::skip_section(const std::string& name) {
  const std::string end = "$End" + name;
  std::size_t from = p_;
  while (true) {
    const std::size_t at = b_.find(end, from);
    if (at == std::string_view::npos)
      fail_here("expected '" + end + "' (end of section $" + name + "), got end of file (truncated file?)");
    const bool starts = at == 0 || is_space(b_[at - 1]);
    const bool ends = at + end.size() == b_.size() || is_space(b_[at + end.size()]);
    if (starts && ends) {
      p_ = at;
      return;
    }
    from = at + 1;
  }
}

RawMesh Parser::parse() {
  RawMesh m;
  if (b_.substr(0, 3) == "\xEF\xBB\xBF") p_ = 3;  // UTF-8 byte order mark
  skip_ws();
  if (p_ >= b_.size()) fail_here("expected '$MeshFormat', got an empty file");
  {
    const std::string_view t = token("'$MeshFormat'");
    if (t != "$MeshFormat") fail_at(p_ - t.size(), "expected '$MeshFormat' (not a gmsh .msh file?), got " + show(t));
  }
  parse_format();
  bool nodes = false, elements = false, names = false, entities = false;
  while (true) {
    skip_ws();
    if (p_ >= b_.size()) break;
    const std::size_t pos = here();
    const std::string_view t = token("a section header");
    if (t.size() < 2 || t[0] != '$') fail_at(pos, "expected a section header ('$Name'), got " + show(t));
    const std::string sec(t.substr(1));
    auto once = [&](bool& seen) {
      if (seen) fail_at(pos, "second $" + sec + " section");
      seen = true;
    };
    if (sec.compare(0, 3, "End") == 0) {
      fail_at(pos, "unexpected " + show(t) + " (no matching section start)");
    } else if (sec == "MeshFormat") {
      fail_at(pos, "second $MeshFormat section");
    } else if (sec == "PhysicalNames") {
      once(names);
      parse_names(m);
    } else if (sec == "Entities" && major_ == 4) {
      once(entities);
      parse_entities(m);
    } else if (sec == "PartitionedEntities") {
      fail_at(pos, "partitioned meshes ($PartitionedEntities) are not supported; save the mesh unpartitioned");
    } else if (sec == "Nodes") {
      once(nodes);
      major_ == 4 ? parse_nodes4(m) : parse_nodes2(m);
    } else if (sec == "Elements") {
      once(elements);
      major_ == 4 ? parse_elements4(m) : parse_elements2(m);
    } else {
      skip_section(sec);
    }
    expect("$End" + sec);
  }
  if (!nodes) fail_here("expected a $Nodes section, got end of file");
  if (!elements) fail_here("expected an $Elements section, got end of file");
  // MSH 4.1: an element is in the physical groups of its entity (none if the entity is unknown).
  for (const Block& b : blocks_) {
    const auto it = entities_.find({b.dim, b.tag});
    const int group = it == entities_.end() ? 0 : it->second;
    for (std::size_t i = 0; i < b.count; ++i) m.elems[b.first + i].group = group;
  }
  return m;
}

// ------------------------------------------------------------------------------------------------
// RawMesh -> Mesh (shared by both front ends).

// MSH 2 lists an element once per physical group: the representative of every element (itself,
// or the first copy with the same type and nodes, which takes the union of the groups).
std::vector<std::size_t> merge_duplicates(RawMesh& raw, const std::vector<std::size_t>& keep) {
  std::vector<std::size_t> rep(raw.elems.size());
  for (std::size_t i = 0; i < rep.size(); ++i) rep[i] = i;
  if (!raw.merge_duplicates) return rep;
  auto nodes_of = [&](std::size_t i) {
    const auto& e = raw.elems[i];
    return std::make_pair(raw.conn.begin() + std::ptrdiff_t(e.first),
                          raw.conn.begin() + std::ptrdiff_t(e.first) + gmsh_type(e.type)->nodes);
  };
  auto less = [&](std::size_t a, std::size_t b) {
    if (raw.elems[a].type != raw.elems[b].type) return raw.elems[a].type < raw.elems[b].type;
    const auto [a0, a1] = nodes_of(a);
    const auto [b0, b1] = nodes_of(b);
    if (std::lexicographical_compare(a0, a1, b0, b1)) return true;
    if (std::lexicographical_compare(b0, b1, a0, a1)) return false;
    return a < b;
  };
  std::vector<std::size_t> order = keep;
  std::sort(order.begin(), order.end(), less);
  for (std::size_t k = 1; k < order.size(); ++k) {
    const std::size_t a = order[k - 1], b = order[k];
    if (raw.elems[a].type != raw.elems[b].type) continue;
    const auto [a0, a1] = nodes_of(a);
    const auto [b0, b1] = nodes_of(b);
    if (!std::equal(a0, a1, b0, b1)) continue;
    rep[b] = rep[a];
    auto& r = raw.elems[rep[b]];
    if (raw.elems[b].group != r.group) {
      std::vector<int> u = raw.groups[size_t(r.group)];
      const auto& g = raw.groups[size_t(raw.elems[b].group)];
      u.insert(u.end(), g.begin(), g.end());
      r.group = raw.intern(std::move(u));
    }
  }
  return rep;
}

}  // namespace

Mesh gmsh_raw::assemble(RawMesh& raw, const std::string& name, const Locator& where) {
  if (raw.elems.empty()) fail(name, "", "the mesh has no elements (expected 2D or 3D cells)");
  int dim = 0;
  for (const auto& e : raw.elems) dim = std::max(dim, gmsh_type(e.type)->dim);
  if (dim < 2)
    fail(name, "",
         "the mesh has no 2D or 3D elements (highest element dimension " + std::to_string(dim) +
             "); fracfsi needs a 2D or 3D mesh");

  // Elements that become cells (dim) or facets (dim-1); anything else of those dimensions is an error.
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < raw.elems.size(); ++i) {
    const auto& e = raw.elems[i];
    const GmshType& t = *gmsh_type(e.type);
    if (t.dim < dim - 1) continue;
    CellType ct;
    if (!fracfsi_type(t.id, ct))
      fail(name, where(e.pos),
           "element " + std::to_string(e.tag) + " is of " + describe_type(t) +
               ", which fracfsi does not read; it reads first-order " +
               (dim == 3 ? "tetrahedra and hexahedra (facets: triangles, quadrilaterals)"
                         : "triangles and quadrilaterals (facets: lines)"));
    keep.push_back(i);
  }

  // MSH 2 lists an element once per physical group: merge copies with the same type and nodes.
  const std::vector<std::size_t> rep = merge_duplicates(raw, keep);

  // Node lookup (tag -> raw index), duplicate tags are an error.
  const std::size_t nraw = raw.node_tags.size();
  std::vector<std::size_t> by_tag(nraw);
  for (std::size_t i = 0; i < nraw; ++i) by_tag[i] = i;
  std::sort(by_tag.begin(), by_tag.end(), [&](std::size_t a, std::size_t b) {
    return raw.node_tags[a] != raw.node_tags[b] ? raw.node_tags[a] < raw.node_tags[b] : a < b;
  });
  for (std::size_t k = 1; k < nraw; ++k)
    if (raw.node_tags[by_tag[k]] == raw.node_tags[by_tag[k - 1]]) {
      std::string first = where(raw.node_pos[by_tag[k - 1]]);  // "line 7: "
      if (first.size() > 2) first = " (first at " + first.substr(0, first.size() - 2) + ")";
      fail(name, where(raw.node_pos[by_tag[k]]),
           "node " + std::to_string(raw.node_tags[by_tag[k]]) + " is defined twice" + first);
    }
  // dense table when the tags are (nearly) contiguous, as gmsh writes them; else binary search
  std::vector<std::ptrdiff_t> dense;
  if (nraw > 0 && raw.node_tags[by_tag.back()] < 2 * std::uint64_t(nraw) + 1024) {
    dense.assign(std::size_t(raw.node_tags[by_tag.back()]) + 1, -1);
    for (std::size_t i : by_tag) dense[std::size_t(raw.node_tags[i])] = std::ptrdiff_t(i);
  }
  auto lookup = [&](std::uint64_t tag) -> std::ptrdiff_t {
    if (!dense.empty()) return tag < dense.size() ? dense[std::size_t(tag)] : -1;
    auto it = std::lower_bound(by_tag.begin(), by_tag.end(), tag,
                               [&](std::size_t i, std::uint64_t t) { return raw.node_tags[i] < t; });
    if (it == by_tag.end() || raw.node_tags[*it] != tag) return -1;
    return std::ptrdiff_t(*it);
  };

  // Resolve the nodes of the kept elements. The clean-up (renumbering, physical groups to
  // regions and boundaries, orientation) is mesh's (mesh/from_elements.hpp).
  ElementList list;
  list.dim = dim;
  for (std::size_t i : keep) {
    if (rep[i] != i) continue;
    const auto& e = raw.elems[i];
    const int nn = gmsh_type(e.type)->nodes;
    CellType ct = CellType::Triangle;
    fracfsi_type(e.type, ct);  // a kept element's type is known
    list.elements.push_back({ct, e.group, list.nodes.size()});
    for (int k = 0; k < nn; ++k) {
      const std::uint64_t tag = raw.conn[e.first + std::size_t(k)];
      const std::ptrdiff_t idx = lookup(tag);
      if (idx < 0)
        fail(name, where(e.pos),
             "element " + std::to_string(e.tag) + " refers to node " + std::to_string(tag) +
                 ", which $Nodes does not define");
      for (int j = 0; j < k; ++j)
        if (raw.conn[e.first + std::size_t(j)] == tag)
          fail(name, where(e.pos),
               "element " + std::to_string(e.tag) + " lists node " + std::to_string(tag) + " twice");
      list.nodes.push_back(std::size_t(idx));
    }
  }
  list.node_tags = std::move(raw.node_tags);
  list.xyz = std::move(raw.xyz);
  auto set_names = [&](const std::vector<int>& tags, int bdim, const char* prefix) {
    std::vector<std::string> names;
    for (int tag : tags) {
      const auto it = raw.names.find({bdim, tag});
      names.push_back(it != raw.names.end() && !it->second.empty() ? it->second : prefix + std::to_string(tag));
    }
    return names;
  };
  for (const auto& tags : raw.groups) {
    list.cell_sets.push_back(set_names(tags, dim, "region_"));
    list.facet_sets.push_back(set_names(tags, dim - 1, "boundary_"));
  }
  return mesh_from_elements(list, name);
}


// ------------------------------------------------------------------------------------------------

Mesh read_gmsh_bytes(std::string_view data, const std::string& name) {
  Parser parser(data, name);
  RawMesh raw = parser.parse();
  const bool binary = parser.binary();
  return assemble(raw, name, [&](std::size_t pos) { return parser.where(pos, binary); });
}

Mesh read_gmsh(std::istream& in, const std::string& name) {
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(name + ": read error");
  return read_gmsh_bytes(data, name);
}

std::string gmsh_raw::read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, expected a gmsh .msh file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file (" + std::strerror(errno) + ")");
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + ": read error (" + std::strerror(errno) + ")");
  return data;
}

Mesh read_gmsh(const std::string& path) { return read_gmsh_bytes(read_file(path), path); }

}  // namespace fracfsi
