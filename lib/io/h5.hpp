// A small RAII layer over the HDF5 C API (HighFive is not packaged in Debian 12).
// Only what the project's formats need: files, groups, 1-D/2-D datasets of double
// and integers, scalar attributes (double, int64, variable-length UTF-8 strings).
// Every failure throws shearagg::Error naming the file and the item.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace shearagg::h5 {

// Owns one hid_t and closes it with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      closer_ = o.closer_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  ~Handle() { reset(); }
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Gives up ownership without closing.
  hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }
  void reset() {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// A location (file or group) with its file name for messages.
class Group {
 public:
  Group(Handle h, std::string file, std::string path, std::uintmax_t file_size = 0)
      : h_(std::move(h)), file_(std::move(file)), path_(std::move(path)), file_size_(file_size) {}
  hid_t id() const { return h_.id(); }
  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string where(const std::string& name) const;  // "file: /path/name"

  bool has(const std::string& name) const;  // link exists
  bool has_attr(const std::string& name) const;
  Group create_group(const std::string& name) const;
  Group open_group(const std::string& name) const;

  // Attributes on this group (or file root).
  void set_attr(const std::string& name, const std::string& value) const;
  void set_attr(const std::string& name, const char* value) const { set_attr(name, std::string(value)); }
  void set_attr(const std::string& name, double value) const;
  void set_attr(const std::string& name, std::int64_t value) const;
  std::string attr_string(const std::string& name) const;
  double attr_double(const std::string& name) const;
  std::int64_t attr_int(const std::string& name) const;

  // Datasets: row-major, shape {rows} or {rows, cols}. `unit` becomes a string
  // attribute "unit" (empty: none).
  void write(const std::string& name, const std::vector<double>& data, std::vector<hsize_t> shape,
             const std::string& unit = "") const;
  void write(const std::string& name, const std::vector<std::int64_t>& data, std::vector<hsize_t> shape,
             const std::string& unit = "") const;
  void write_strings(const std::string& name, const std::vector<std::string>& data) const;
  // Readers check rank and (where given, >= 0) the expected extents; returns shape.
  std::vector<double> read_doubles(const std::string& name, std::vector<hsize_t>* shape = nullptr) const;
  std::vector<std::int64_t> read_ints(const std::string& name, std::vector<hsize_t>* shape = nullptr) const;
  std::vector<std::string> read_strings(const std::string& name) const;
  std::string dataset_attr_string(const std::string& dataset, const std::string& attr) const;

  // Files being written: flushes every buffered byte to the file and closes it,
  // checking both (a full disk or a file-size limit shows up here, when HDF5 writes
  // its metadata). Error(Io) naming the file. Call it on the root of a file from
  // create_file after every group and dataset of it is closed (out of scope).
  void close_file();

  // Number of elements of dataset `ds` with extents `shape`, checked against the file
  // (Error(Input) naming the dataset when the declared size cannot be stored in it).
  hsize_t checked_extent(const std::string& name, const std::vector<hsize_t>& shape, hid_t ds,
                         size_t file_element_size) const;

 private:
  Handle h_;
  std::string file_;
  std::string path_;
  std::uintmax_t file_size_ = 0;  // size of the file read (0: a file being written); bounds every read
};

// Datasets with data are written chunked (one chunk) with HDF5's Fletcher32 checksum,
// which every read verifies: a corrupted data block is a read error, not wrong values.
// Readers bound each dataset's declared extent by the size of the file and by the
// dataset's stored size, so a corrupted dataspace cannot make them allocate more than
// the file holds; attributes must be scalar.
// Creates (truncating) an HDF5 file. Use through write_atomically.
Group create_file(const std::string& path);
// Opens an existing HDF5 file read-only; Error(Input) if missing or not HDF5.
Group open_file(const std::string& path);

// Runs `read` (a complete read of `path`) first in a forked child process, then, if
// the child did not die of a signal, returns and the caller reads for real. HDF5 1.10
// does not bounds-check references into its global heap: a corrupted variable-length
// string (attribute or dataset) can crash the library inside H5Aread/H5Dread. A child
// that dies (a signal, a non-zero exit such as AddressSanitizer's report of an
// out-of-bounds read inside HDF5, or longer than `timeout_s`) means the file is corrupt: Error(Input)
// naming it. A child that fails with an error is not reported here: the caller's own
// read fails the same way (reads are deterministic) and reports the item.
void probe_read(const std::string& path, const std::function<void()>& read, unsigned timeout_s = 120);

}  // namespace shearagg::h5
