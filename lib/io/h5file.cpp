#include "io/h5file.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "base/error.hpp"
#include "base/memory_limit.hpp"
#include "base/parallel.hpp"

// Parallel HDF5 (the mpio driver) with the PETSc build, which links libhdf5-openmpi (docs/scale.md).
#if defined(FRACFSI_HAVE_PETSC) && defined(H5_HAVE_PARALLEL)
#define FRACFSI_PARALLEL_HDF5 1
#endif

namespace fracfsi::h5 {

namespace {

// HDF5 prints a stack on every failed call by default; fracfsi reports its own one-line errors.
struct Silence {
  Silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
} silence_once;

// Owns one HDF5 id and closes it with the matching H5*close function.
template <herr_t (*Close)(hid_t)>
struct Owned {
  hid_t id;
  explicit Owned(hid_t i) : id(i) {}
  Owned(const Owned&) = delete;
  ~Owned() {
    if (id >= 0) Close(id);
  }
};
using Handle = Owned<H5Oclose>;  // groups, datasets, any object
using Space = Owned<H5Sclose>;
using Type = Owned<H5Tclose>;
using Attr = Owned<H5Aclose>;
using Plist = Owned<H5Pclose>;

}  // namespace

bool is_hdf5(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && std::string(sig, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

File File::open_read(const std::string& path) {
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw InputError(path + ": cannot open file (missing or unreadable)");
  if (!is_hdf5(path)) throw InputError(path + ": not an HDF5 file");
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) {
    // HDF5 file locking: a file another process holds open for writing fails to open, and opens
    // without the lock. Tell that apart from a damaged file.
    Plist fapl(H5Pcreate(H5P_FILE_ACCESS));
    H5Pset_file_locking(fapl.id, false, true);
    const hid_t unlocked = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.id);
    if (unlocked >= 0) {
      H5Fclose(unlocked);
      throw InputError(path + ": locked by another process that has it open for writing (HDF5 file locking); wait "
                       "for the writer to finish, or set HDF5_USE_FILE_LOCKING=FALSE if no writer is running");
    }
    throw InputError(path + ": cannot open as HDF5 (truncated or corrupt file)");
  }
  return File(id, path);
}

File File::create(const std::string& path) {
  Plist fcpl(H5Pcreate(H5P_FILE_CREATE));
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id, H5P_DEFAULT);
  if (id < 0) throw InputError(path + ": cannot create HDF5 file");
  return File(id, path);
}

File File::create_parallel(const std::string& path) {
#ifdef FRACFSI_PARALLEL_HDF5
  Plist fapl(H5Pcreate(H5P_FILE_ACCESS));
  H5Pset_fapl_mpio(fapl.id, mpi_world_comm(), MPI_INFO_NULL);
  hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id);
  if (id < 0) throw InputError(path + ": cannot create HDF5 file");
  return File(id, path, true, "mpio, " + std::to_string(mpi_size()) + " ranks");
#else
  throw InputError(path + ": this fracfsi was built without parallel HDF5");
#endif
}

File::File(File&& o) noexcept
    : id_(o.id_), path_(std::move(o.path_)), parallel_(o.parallel_), driver_(std::move(o.driver_)) {
  o.id_ = -1;
}
File& File::operator=(File&& o) noexcept {
  std::swap(id_, o.id_);
  std::swap(path_, o.path_);
  std::swap(parallel_, o.parallel_);
  std::swap(driver_, o.driver_);
  return *this;
}
File::~File() { close(); }
void File::close() {
  if (id_ >= 0) H5Fclose(id_);
  id_ = -1;
}
void File::abandon() {
  if (!parallel_) close();
  id_ = -1;
}

RowSlice my_rows(std::int64_t rows) {
  const std::int64_t ranks = mpi_size(), r = mpi_rank(), base = rows / ranks, extra = rows % ranks;
  return {r * base + std::min(r, extra), base + (r < extra ? 1 : 0)};
}

std::string File::where(const std::string& obj) const { return path_ + ": " + obj + ": "; }

bool File::exists(const std::string& obj) const {
  if (obj == "/" || obj.empty()) return true;
  std::string partial;
  std::stringstream ss(obj);
  std::string part;
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    partial += "/" + part;
    if (H5Lexists(id_, partial.c_str(), H5P_DEFAULT) <= 0) return false;
    if (H5Oexists_by_name(id_, partial.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

bool File::is_group(const std::string& obj) const {
  if (!exists(obj)) return false;
  H5O_info_t info;
  if (H5Oget_info_by_name2(id_, obj.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) return false;
  return info.type == H5O_TYPE_GROUP;
}

std::vector<std::string> File::children(const std::string& group) const {
  std::vector<std::string> out;
  if (!is_group(group)) return out;
  Handle g(H5Gopen2(id_, group.c_str(), H5P_DEFAULT));
  H5G_info_t info;
  if (g.id < 0 || H5Gget_info(g.id, &info) < 0) throw InputError(where(group) + "cannot list group");
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    ssize_t n = H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (n < 0) continue;
    std::string name(size_t(n) + 1, '\0');
    H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(), H5P_DEFAULT);
    name.resize(size_t(n));
    out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void File::make_groups(const std::string& group) {
  std::string partial;
  std::stringstream ss(group);
  std::string part;
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    partial += "/" + part;
    if (H5Lexists(id_, partial.c_str(), H5P_DEFAULT) > 0) continue;
    hid_t g = H5Gcreate2(id_, partial.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) throw InputError(where(partial) + "cannot create group");
    H5Gclose(g);
  }
}

static void parent_groups(File& f, const std::string& ds) {
  auto slash = ds.find_last_of('/');
  if (slash != std::string::npos && slash > 0) f.make_groups(ds.substr(0, slash));
}

// Rows [first, first + count) of dataset `ds` (rows, cols) from `mine`; the whole dataset when serial.
static void write_any(File& f, const std::string& ds, hid_t memtype, hid_t filetype, const void* mine,
                      std::int64_t rows, std::int64_t cols, std::int64_t first, std::int64_t count) {
  if (first < 0 || count < 0 || first + count > rows || (!f.parallel() && count != rows))
    throw InputError(f.where(ds) + "row slice outside the dataset");
  parent_groups(f, ds);
  hsize_t dims[2] = {hsize_t(rows), hsize_t(cols)};
  Space space(H5Screate_simple(cols > 0 ? 2 : 1, dims, nullptr));
  // Compress large datasets (chunked, deflate 4): smaller files, still readable everywhere.
  Plist dcpl(H5Pcreate(H5P_DATASET_CREATE));
  const std::int64_t n = rows * std::max<std::int64_t>(cols, 1);
  if (n > 4096) {
    hsize_t chunk[2] = {hsize_t(std::min<std::int64_t>(rows, std::max<std::int64_t>(1, 65536 / std::max<std::int64_t>(cols, 1)))),
                        hsize_t(std::max<std::int64_t>(cols, 1))};
    H5Pset_chunk(dcpl.id, cols > 0 ? 2 : 1, chunk);
    H5Pset_shuffle(dcpl.id);
    H5Pset_deflate(dcpl.id, 4);
  }
  if (H5Lexists(f.id(), ds.c_str(), H5P_DEFAULT) > 0) H5Ldelete(f.id(), ds.c_str(), H5P_DEFAULT);
  hid_t d = H5Dcreate2(f.id(), ds.c_str(), filetype, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT);
  if (d < 0) throw InputError(f.where(ds) + "cannot create dataset");
  herr_t st = 0;
  if (n > 0 && !f.parallel()) {
    st = H5Dwrite(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, mine);
  } else if (n > 0) {
#ifdef FRACFSI_PARALLEL_HDF5
    // Collective, as the compressed (chunked) datasets need; a rank without rows selects none.
    const hsize_t c = hsize_t(std::max<std::int64_t>(cols, 1));
    hsize_t start[2] = {hsize_t(first), 0}, mdims[2] = {hsize_t(std::max<std::int64_t>(count, 1)), c},
            cnt[2] = {hsize_t(count), c};
    Space mem(H5Screate_simple(cols > 0 ? 2 : 1, mdims, nullptr));
    if (count > 0) {
      H5Sselect_hyperslab(space.id, H5S_SELECT_SET, start, nullptr, cnt, nullptr);
    } else {
      H5Sselect_none(space.id);
      H5Sselect_none(mem.id);
    }
    Plist dxpl(H5Pcreate(H5P_DATASET_XFER));
    H5Pset_dxpl_mpio(dxpl.id, H5FD_MPIO_COLLECTIVE);
    st = H5Dwrite(d, memtype, mem.id, space.id, dxpl.id, mine);
#endif
  }
  H5Dclose(d);
  if (st < 0) throw InputError(f.where(ds) + "cannot write dataset");
}

void File::write_rows(const std::string& ds, const double* mine, std::int64_t rows, std::int64_t cols,
                      std::int64_t first, std::int64_t count) {
  write_any(*this, ds, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, mine, rows, cols, first, count);
}
void File::write_rows(const std::string& ds, const std::int64_t* mine, std::int64_t rows, std::int64_t cols,
                      std::int64_t first, std::int64_t count) {
  write_any(*this, ds, H5T_NATIVE_INT64, H5T_STD_I64LE, mine, rows, cols, first, count);
}
void File::write(const std::string& ds, const double* data, std::int64_t rows, std::int64_t cols) {
  const RowSlice s = parallel_ ? my_rows(rows) : RowSlice{0, rows};
  write_rows(ds, data + s.first * std::max<std::int64_t>(cols, 1), rows, cols, s.first, s.count);
}
void File::write(const std::string& ds, const std::int64_t* data, std::int64_t rows, std::int64_t cols) {
  const RowSlice s = parallel_ ? my_rows(rows) : RowSlice{0, rows};
  write_rows(ds, data + s.first * std::max<std::int64_t>(cols, 1), rows, cols, s.first, s.count);
}

std::vector<std::int64_t> File::shape(const std::string& ds) const {
  if (!exists(ds)) throw InputError(where(ds) + "missing dataset");
  Handle d(H5Dopen2(id_, ds.c_str(), H5P_DEFAULT));
  if (d.id < 0) throw InputError(where(ds) + "not a dataset");
  Space s(H5Dget_space(d.id));
  int rank = H5Sget_simple_extent_ndims(s.id);
  if (rank < 0 || rank > 2) throw InputError(where(ds) + "expected a 1-D or 2-D dataset, found rank " + std::to_string(rank));
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(s.id, dims, nullptr);
  std::vector<std::int64_t> out;
  for (int k = 0; k < rank; ++k) out.push_back(std::int64_t(dims[k]));
  if (rank == 0) out.push_back(1);
  return out;
}

static H5T_class_t type_class(const File& f, const std::string& ds) {
  f.shape(ds);  // existence check
  Handle d(H5Dopen2(f.id(), ds.c_str(), H5P_DEFAULT));
  Type t(H5Dget_type(d.id));
  return H5Tget_class(t.id);
}

bool File::is_float(const std::string& ds) const { return type_class(*this, ds) == H5T_FLOAT; }
bool File::is_integer(const std::string& ds) const { return type_class(*this, ds) == H5T_INTEGER; }

template <class T>
static std::vector<T> read_any(const File& f, const std::string& ds, hid_t memtype, H5T_class_t want,
                               const char* what, std::int64_t& rows, std::int64_t& cols) {
  auto sh = f.shape(ds);
  if (type_class(f, ds) != want) throw InputError(f.where(ds) + "wrong dtype, expected " + what);
  rows = sh[0];
  cols = sh.size() > 1 ? sh[1] : 1;
  // The declared size, checked before the allocation (a small file may declare 1e10 x 3).
  require_memory(double(rows) * double(cols) * double(sizeof(T)),
                 f.where(ds) + "the declared " + std::to_string(rows) + " x " + std::to_string(cols) + " dataset",
                 "is the file damaged? else raise --max-memory");
  std::vector<T> out(size_t(rows * cols));
  if (out.empty()) return out;
  Handle d(H5Dopen2(f.id(), ds.c_str(), H5P_DEFAULT));
  if (H5Dread(d.id, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    throw InputError(f.where(ds) + "cannot read dataset (truncated or corrupt file)");
  return out;
}

std::vector<double> File::read_double(const std::string& ds, std::int64_t& rows, std::int64_t& cols) const {
  return read_any<double>(*this, ds, H5T_NATIVE_DOUBLE, H5T_FLOAT, "float64", rows, cols);
}
std::vector<std::int64_t> File::read_int(const std::string& ds, std::int64_t& rows, std::int64_t& cols) const {
  return read_any<std::int64_t>(*this, ds, H5T_NATIVE_INT64, H5T_INTEGER, "integer", rows, cols);
}
std::vector<double> File::read_double(const std::string& ds) const {
  std::int64_t r, c;
  return read_double(ds, r, c);
}
std::vector<std::int64_t> File::read_int(const std::string& ds) const {
  std::int64_t r, c;
  return read_int(ds, r, c);
}

// ---- attributes ------------------------------------------------------------------------------

static void put_attr(File& f, const std::string& obj, const std::string& name, hid_t memtype,
                     hid_t filetype, const void* data, hsize_t n, bool scalar) {
  Handle o(H5Oopen(f.id(), obj.c_str(), H5P_DEFAULT));
  if (o.id < 0) throw InputError(f.where(obj) + "cannot open object for attribute " + name);
  if (H5Aexists(o.id, name.c_str()) > 0) H5Adelete(o.id, name.c_str());
  Space s(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr));
  Attr a(H5Acreate2(o.id, name.c_str(), filetype, s.id, H5P_DEFAULT, H5P_DEFAULT));
  if (a.id < 0 || (n > 0 && H5Awrite(a.id, memtype, data) < 0)) throw InputError(f.where(obj) + "cannot write attribute " + name);
}

// Attribute values must agree on the ranks of a parallel file (timings do not): rank 0's.
void File::set_attr(const std::string& obj, const std::string& name, const std::string& value0) {
  std::string value = value0;
  if (parallel_) mpi_broadcast(value);
  // variable-length UTF-8: h5py returns str, not bytes
  Type t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.id, H5T_VARIABLE);
  H5Tset_cset(t.id, H5T_CSET_UTF8);
  const char* p = value.c_str();
  put_attr(*this, obj, name, t.id, t.id, &p, 1, true);
}
void File::set_attr(const std::string& obj, const std::string& name, double value) {
  if (parallel_) mpi_broadcast(&value, 1);
  put_attr(*this, obj, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, &value, 1, true);
}
void File::set_attr(const std::string& obj, const std::string& name, std::int64_t value) {
  if (parallel_) mpi_broadcast(&value, 1);
  put_attr(*this, obj, name, H5T_NATIVE_INT64, H5T_STD_I64LE, &value, 1, true);
}
void File::set_attr(const std::string& obj, const std::string& name, const std::vector<std::int64_t>& v0) {
  auto v = v0;
  if (parallel_) mpi_broadcast(v);
  put_attr(*this, obj, name, H5T_NATIVE_INT64, H5T_STD_I64LE, v.data(), v.size(), false);
}
void File::set_attr(const std::string& obj, const std::string& name, const std::vector<double>& v0) {
  auto v = v0;
  if (parallel_) mpi_broadcast(v);
  put_attr(*this, obj, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, v.data(), v.size(), false);
}
void File::set_attr(const std::string& obj, const std::string& name, const std::vector<std::string>& v0) {
  auto v = v0;
  if (parallel_) mpi_broadcast(v);
  // variable-length UTF-8 strings: h5py reads them as a list of str
  Type t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.id, H5T_VARIABLE);
  H5Tset_cset(t.id, H5T_CSET_UTF8);
  std::vector<const char*> ptrs;
  for (const auto& s : v) ptrs.push_back(s.c_str());
  put_attr(*this, obj, name, t.id, t.id, ptrs.data(), ptrs.size(), false);
}

bool File::has_attr(const std::string& obj, const std::string& name) const {
  if (!exists(obj)) return false;
  return H5Aexists_by_name(id_, obj.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::string> File::attr_names(const std::string& obj) const {
  std::vector<std::string> out;
  Handle o(H5Oopen(id_, obj.c_str(), H5P_DEFAULT));
  if (o.id < 0) return out;
  H5O_info_t info;
  H5Oget_info2(o.id, &info, H5O_INFO_NUM_ATTRS);
  for (hsize_t k = 0; k < info.num_attrs; ++k) {
    ssize_t n = H5Aget_name_by_idx(o.id, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (n < 0) continue;
    std::string s(size_t(n) + 1, '\0');
    H5Aget_name_by_idx(o.id, ".", H5_INDEX_NAME, H5_ITER_INC, k, s.data(), s.size(), H5P_DEFAULT);
    s.resize(size_t(n));
    out.push_back(s);
  }
  return out;
}

static hid_t open_attr(const File& f, const std::string& obj, const std::string& name) {
  if (!f.has_attr(obj, name)) throw InputError(f.where(obj) + "missing attribute '" + name + "'");
  return H5Aopen_by_name(f.id(), obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
}

std::string File::attr_string(const std::string& obj, const std::string& name) const {
  Attr a(open_attr(*this, obj, name));
  Type t(H5Aget_type(a.id));
  if (H5Tget_class(t.id) != H5T_STRING) throw InputError(where(obj) + "attribute '" + name + "' is not a string");
  Space s(H5Aget_space(a.id));
  if (H5Sget_simple_extent_npoints(s.id) != 1) throw InputError(where(obj) + "attribute '" + name + "' is not a scalar string");
  if (H5Tis_variable_str(t.id) > 0) {
    char* p = nullptr;
    if (H5Aread(a.id, t.id, &p) < 0 || !p) throw InputError(where(obj) + "cannot read attribute " + name);
    std::string out(p);
    H5free_memory(p);
    return out;
  }
  size_t n = H5Tget_size(t.id);
  std::string out(n, '\0');
  if (H5Aread(a.id, t.id, out.data()) < 0) throw InputError(where(obj) + "cannot read attribute " + name);
  out.resize(std::strlen(out.c_str()));
  return out;
}

double File::attr_double(const std::string& obj, const std::string& name) const {
  Attr a(open_attr(*this, obj, name));
  Space s(H5Aget_space(a.id));
  if (H5Sget_simple_extent_npoints(s.id) != 1) throw InputError(where(obj) + "attribute '" + name + "' is not a scalar");
  double v = 0;
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0) throw InputError(where(obj) + "attribute '" + name + "' is not numeric");
  return v;
}

std::vector<std::int64_t> File::attr_ints(const std::string& obj, const std::string& name) const {
  Attr a(open_attr(*this, obj, name));
  Type t(H5Aget_type(a.id));
  if (H5Tget_class(t.id) != H5T_INTEGER) throw InputError(where(obj) + "attribute '" + name + "' is not integer");
  Space s(H5Aget_space(a.id));
  std::vector<std::int64_t> v(size_t(std::max<hssize_t>(0, H5Sget_simple_extent_npoints(s.id))));
  if (!v.empty() && H5Aread(a.id, H5T_NATIVE_INT64, v.data()) < 0) throw InputError(where(obj) + "cannot read attribute " + name);
  return v;
}

}  // namespace fracfsi::h5
