// Thin RAII layer over the HDF5 C API: typed datasets and attributes with validation that
// names the file and dataset in every error (InputError). Layout: docs/hdf5-layout.md.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fracfsi::h5 {

// An open HDF5 file; closes on destruction.
class File {
 public:
  static File open_read(const std::string& path);  // InputError on missing / not HDF5
  static File create(const std::string& path);     // truncates
  // Created by all ranks together with HDF5's mpio driver (docs/scale.md): every call that creates
  // or changes an object is collective; datasets are written in row slices (write_rows), attributes
  // with rank 0's values. Without parallel HDF5 an InputError.
  static File create_parallel(const std::string& path);
  File(File&& o) noexcept;
  File& operator=(File&& o) noexcept;
  File(const File&) = delete;
  ~File();
  void close();  // idempotent; collective on a parallel file
  // Forgets a parallel file without the collective close, for a rank that fails alone (the tool
  // then aborts all ranks); close() on a serial one.
  void abandon();

  bool parallel() const { return parallel_; }
  const std::string& driver() const { return driver_; }  // "sec2" or "mpio, N ranks"

  hid_t id() const { return id_; }
  const std::string& path() const { return path_; }
  bool exists(const std::string& obj) const;            // any link along the path missing -> false
  bool is_group(const std::string& obj) const;
  std::vector<std::string> children(const std::string& group) const;  // sorted names
  void make_groups(const std::string& group);           // mkdir -p

  // Datasets: row-major arrays with shape (rows, cols); cols == 0 writes a 1-D dataset. `data`
  // holds all rows (replicated on the ranks of a parallel file, each writing its my_rows()).
  void write(const std::string& ds, const double* data, std::int64_t rows, std::int64_t cols);
  void write(const std::string& ds, const std::int64_t* data, std::int64_t rows, std::int64_t cols);
  void write(const std::string& ds, const std::vector<double>& v) { write(ds, v.data(), v.size(), 0); }
  void write(const std::string& ds, const std::vector<std::int64_t>& v) { write(ds, v.data(), v.size(), 0); }
  // Rows [first, first + count) of the (rows, cols) dataset, `mine` holding only them: on a parallel
  // file every rank calls it with its own slice (count 0 allowed), on a serial one first = 0, count = rows.
  void write_rows(const std::string& ds, const double* mine, std::int64_t rows, std::int64_t cols, std::int64_t first,
                  std::int64_t count);
  void write_rows(const std::string& ds, const std::int64_t* mine, std::int64_t rows, std::int64_t cols,
                  std::int64_t first, std::int64_t count);

  // Shape of a dataset (1 or 2 entries); InputError if missing or not a dataset.
  std::vector<std::int64_t> shape(const std::string& ds) const;
  bool is_float(const std::string& ds) const;
  bool is_integer(const std::string& ds) const;
  // Read whole datasets, checking type class and rank; shape returned through rows/cols (cols = 1 for 1-D).
  std::vector<double> read_double(const std::string& ds, std::int64_t& rows, std::int64_t& cols) const;
  std::vector<std::int64_t> read_int(const std::string& ds, std::int64_t& rows, std::int64_t& cols) const;
  std::vector<double> read_double(const std::string& ds) const;
  std::vector<std::int64_t> read_int(const std::string& ds) const;

  // Attributes on a group or dataset.
  void set_attr(const std::string& obj, const std::string& name, const std::string& value);
  void set_attr(const std::string& obj, const std::string& name, double value);
  void set_attr(const std::string& obj, const std::string& name, std::int64_t value);
  void set_attr(const std::string& obj, const std::string& name, const std::vector<std::int64_t>& v);
  void set_attr(const std::string& obj, const std::string& name, const std::vector<double>& v);
  void set_attr(const std::string& obj, const std::string& name, const std::vector<std::string>& v);
  bool has_attr(const std::string& obj, const std::string& name) const;
  std::string attr_string(const std::string& obj, const std::string& name) const;
  double attr_double(const std::string& obj, const std::string& name) const;
  std::vector<std::int64_t> attr_ints(const std::string& obj, const std::string& name) const;
  std::vector<std::string> attr_names(const std::string& obj) const;

  // "FILE: DATASET: " prefix for error messages.
  std::string where(const std::string& obj) const;

 private:
  File(hid_t id, std::string path, bool parallel = false, std::string driver = "sec2")
      : id_(id), path_(std::move(path)), parallel_(parallel), driver_(std::move(driver)) {}
  hid_t id_ = -1;
  std::string path_;
  bool parallel_ = false;
  std::string driver_;
};

// This rank's contiguous slice [first, first + count) of `rows` rows (all of them on one rank;
// the first rows % ranks ranks get one more).
struct RowSlice {
  std::int64_t first = 0, count = 0;
};
RowSlice my_rows(std::int64_t rows);

// True if the file starts with the HDF5 signature.
bool is_hdf5(const std::string& path);

}  // namespace fracfsi::h5
