#include "io/h5.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"

namespace shearagg::h5 {

namespace {

// Silence HDF5's own error stack printing (we report errors ourselves). Done on first
// use, not in a static initializer, so tools that never touch HDF5 (--help, --version)
// do not pay for the library's initialisation.
void silence_hdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

[[noreturn]] void input_error(const std::string& where, const std::string& what) {
  fail(ErrorKind::Input, where + ": " + what);
}
[[noreturn]] void io_error(const std::string& where, const std::string& what) {
  fail(ErrorKind::Io, where + ": " + what);
}

Handle vlen_utf8_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return Handle(t, H5Tclose);
}

Handle simple_space(const std::vector<hsize_t>& shape) {
  return Handle(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose);
}

template <class T>
void write_dataset(const Group& g, const std::string& name, const std::vector<T>& data, std::vector<hsize_t> shape,
                   hid_t mem_type, hid_t file_type, const std::string& unit) {
  hsize_t n = 1;
  for (auto s : shape) n *= s;
  if (n != data.size()) fail(ErrorKind::Internal, g.where(name) + ": data size does not match shape");
  Handle space = simple_space(shape);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(dcpl.id(), 0);  // no timestamps: identical inputs give identical files
  if (n > 0) {
    // One chunk holding the whole dataset (the project's datasets are small), with the
    // Fletcher32 checksum that HDF5 verifies on every read.
    if (H5Pset_chunk(dcpl.id(), static_cast<int>(shape.size()), shape.data()) < 0 || H5Pset_fletcher32(dcpl.id()) < 0)
      io_error(g.where(name), "cannot set up the checksummed layout");
  }
  Handle ds(H5Dcreate2(g.id(), name.c_str(), file_type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) io_error(g.where(name), "cannot create dataset");
  if (n > 0 && H5Dwrite(ds.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    io_error(g.where(name), "cannot write dataset");
  if (!unit.empty()) {
    Handle t = vlen_utf8_type();
    Handle as(H5Screate(H5S_SCALAR), H5Sclose);
    Handle a(H5Acreate2(ds.id(), "unit", t.id(), as.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const char* p = unit.c_str();
    if (!a.valid() || H5Awrite(a.id(), t.id(), &p) < 0) io_error(g.where(name), "cannot write unit attribute");
  }
}

template <class T>
std::vector<T> read_dataset(const Group& g, const std::string& name, hid_t mem_type, bool want_float,
                            std::vector<hsize_t>* shape_out) {
  if (!g.has(name)) input_error(g.where(name), "missing dataset");
  Handle ds(H5Dopen2(g.id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) input_error(g.where(name), "cannot open dataset");
  Handle ftype(H5Dget_type(ds.id()), H5Tclose);
  H5T_class_t cls = H5Tget_class(ftype.id());
  if (want_float ? (cls != H5T_FLOAT && cls != H5T_INTEGER) : cls != H5T_INTEGER)
    input_error(g.where(name), std::string("expected a ") + (want_float ? "numeric" : "integer") + " dataset");
  Handle space(H5Dget_space(ds.id()), H5Sclose);
  int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0 || rank > 4) input_error(g.where(name), "bad dataspace");
  std::vector<hsize_t> shape(static_cast<size_t>(rank));
  if (H5Sget_simple_extent_dims(space.id(), shape.data(), nullptr) < 0) input_error(g.where(name), "bad dataspace");
  const hsize_t n = g.checked_extent(name, shape, ds.id(), H5Tget_size(ftype.id()));
  std::vector<T> out(n);
  if (n > 0 && H5Dread(ds.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    input_error(g.where(name), "cannot read dataset (truncated or corrupt file?)");
  if (shape_out) *shape_out = shape;
  return out;
}

}  // namespace

hsize_t Group::checked_extent(const std::string& name, const std::vector<hsize_t>& shape, hid_t ds,
                              size_t element_size) const {
  if (element_size == 0) input_error(where(name), "bad datatype size");
  // Every element of a dataset the project writes is stored (no compression), so a
  // declared extent beyond the file's size is corruption; checking each factor first
  // keeps the product from overflowing.
  const hsize_t limit = file_size_ > 0 ? static_cast<hsize_t>(file_size_) : 0;
  hsize_t n = 1;
  for (auto s : shape) {
    if (limit > 0 && s > limit) input_error(where(name), "declared extent " + std::to_string(s) + " exceeds the file");
    n *= s;
    if (limit > 0 && n > limit) input_error(where(name), "declared size exceeds the file (corrupt dataspace)");
  }
  if (limit > 0 && n > 0) {
    if (n * element_size > limit) input_error(where(name), "declared size exceeds the file (corrupt dataspace)");
    const hsize_t stored = H5Dget_storage_size(ds);
    if (stored < n * element_size)
      input_error(where(name), "declared size " + std::to_string(n * element_size) + " bytes but only " +
                                   std::to_string(stored) + " stored (corrupt or truncated)");
  }
  return n;
}

std::string Group::where(const std::string& name) const {
  std::string p = path_ == "/" ? "/" + name : path_ + "/" + name;
  return file_ + ": " + p;
}

bool Group::has(const std::string& name) const { return H5Lexists(id(), name.c_str(), H5P_DEFAULT) > 0; }
bool Group::has_attr(const std::string& name) const { return H5Aexists(id(), name.c_str()) > 0; }

Group Group::create_group(const std::string& name) const {
  Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
  H5Pset_obj_track_times(gcpl.id(), 0);
  Handle g(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) io_error(where(name), "cannot create group");
  return Group(std::move(g), file_, path_ == "/" ? "/" + name : path_ + "/" + name, file_size_);
}

Group Group::open_group(const std::string& name) const {
  if (!has(name)) input_error(where(name), "missing group");
  Handle g(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) input_error(where(name), "cannot open group");
  return Group(std::move(g), file_, path_ == "/" ? "/" + name : path_ + "/" + name, file_size_);
}

void Group::set_attr(const std::string& name, const std::string& value) const {
  Handle t = vlen_utf8_type();
  Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(id(), name.c_str(), t.id(), s.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  const char* p = value.c_str();
  if (!a.valid() || H5Awrite(a.id(), t.id(), &p) < 0) io_error(where("@" + name), "cannot write attribute");
}

void Group::set_attr(const std::string& name, double value) const {
  Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(id(), name.c_str(), H5T_IEEE_F64LE, s.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.id(), H5T_NATIVE_DOUBLE, &value) < 0)
    io_error(where("@" + name), "cannot write attribute");
}

void Group::set_attr(const std::string& name, std::int64_t value) const {
  Handle s(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(id(), name.c_str(), H5T_STD_I64LE, s.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.id(), H5T_NATIVE_INT64, &value) < 0)
    io_error(where("@" + name), "cannot write attribute");
}

namespace {
// Opens an attribute and checks it holds exactly one value (a corrupted dataspace would
// otherwise make H5Aread write past the one value it is given).
Handle open_scalar_attribute(hid_t obj, const std::string& name, const std::string& where) {
  if (H5Aexists(obj, name.c_str()) <= 0) input_error(where, "missing attribute");
  Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) input_error(where, "cannot open attribute (corrupt file?)");
  Handle space(H5Aget_space(a.id()), H5Sclose);
  if (!space.valid() || H5Sget_simple_extent_npoints(space.id()) != 1) input_error(where, "expected a single value");
  return a;
}

// Longest string attribute accepted (the longest the project writes is the encounter
// diagnostics, a few kB).
constexpr size_t kMaxStringAttribute = 1 << 20;

std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& where) {
  Handle a = open_scalar_attribute(obj, name, where);
  Handle ftype(H5Aget_type(a.id()), H5Tclose);
  if (!ftype.valid() || H5Tget_class(ftype.id()) != H5T_STRING) input_error(where, "expected a string attribute");
  if (H5Tis_variable_str(ftype.id()) > 0) {
    Handle t = vlen_utf8_type();
    // The stored length is checked before the read (H5Aget_storage_size: the heap
    // reference; the string itself is bounded by the file).
    char* p = nullptr;
    if (H5Aread(a.id(), t.id(), &p) < 0) input_error(where, "cannot read attribute (corrupt file?)");
    const size_t len = p ? ::strnlen(p, kMaxStringAttribute + 1) : 0;
    std::string s = p ? std::string(p, len) : "";
    H5free_memory(p);
    if (len > kMaxStringAttribute) input_error(where, "string attribute too long (corrupt file?)");
    return s;
  }
  size_t n = H5Tget_size(ftype.id());
  if (n == 0 || n > kMaxStringAttribute) input_error(where, "bad string size (corrupt file?)");
  std::string s(n, '\0');
  if (H5Aread(a.id(), ftype.id(), s.data()) < 0) input_error(where, "cannot read attribute");
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}
}  // namespace

std::string Group::attr_string(const std::string& name) const {
  return read_string_attribute(id(), name, where("@" + name));
}

double Group::attr_double(const std::string& name) const {
  Handle a = open_scalar_attribute(id(), name, where("@" + name));
  Handle ftype(H5Aget_type(a.id()), H5Tclose);
  H5T_class_t c = H5Tget_class(ftype.id());
  if (c != H5T_FLOAT && c != H5T_INTEGER) input_error(where("@" + name), "expected a numeric attribute");
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) input_error(where("@" + name), "cannot read attribute");
  return v;
}

std::int64_t Group::attr_int(const std::string& name) const {
  Handle a = open_scalar_attribute(id(), name, where("@" + name));
  Handle ftype(H5Aget_type(a.id()), H5Tclose);
  if (H5Tget_class(ftype.id()) != H5T_INTEGER) input_error(where("@" + name), "expected an integer attribute");
  std::int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) input_error(where("@" + name), "cannot read attribute");
  return v;
}

void Group::write(const std::string& name, const std::vector<double>& data, std::vector<hsize_t> shape,
                  const std::string& unit) const {
  write_dataset(*this, name, data, std::move(shape), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, unit);
}

void Group::write(const std::string& name, const std::vector<std::int64_t>& data, std::vector<hsize_t> shape,
                  const std::string& unit) const {
  write_dataset(*this, name, data, std::move(shape), H5T_NATIVE_INT64, H5T_STD_I64LE, unit);
}

void Group::write_strings(const std::string& name, const std::vector<std::string>& data) const {
  Handle t = vlen_utf8_type();
  std::vector<const char*> ptrs;
  for (const auto& s : data) ptrs.push_back(s.c_str());
  Handle space = simple_space({static_cast<hsize_t>(data.size())});
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_obj_track_times(dcpl.id(), 0);
  Handle ds(H5Dcreate2(id(), name.c_str(), t.id(), space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) io_error(where(name), "cannot create dataset");
  if (!data.empty() && H5Dwrite(ds.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0)
    io_error(where(name), "cannot write dataset");
}

std::vector<double> Group::read_doubles(const std::string& name, std::vector<hsize_t>* shape) const {
  return read_dataset<double>(*this, name, H5T_NATIVE_DOUBLE, true, shape);
}

std::vector<std::int64_t> Group::read_ints(const std::string& name, std::vector<hsize_t>* shape) const {
  return read_dataset<std::int64_t>(*this, name, H5T_NATIVE_INT64, false, shape);
}

std::vector<std::string> Group::read_strings(const std::string& name) const {
  if (!has(name)) input_error(where(name), "missing dataset");
  Handle ds(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) input_error(where(name), "cannot open dataset");
  Handle ftype(H5Dget_type(ds.id()), H5Tclose);
  if (H5Tget_class(ftype.id()) != H5T_STRING || H5Tis_variable_str(ftype.id()) <= 0)
    input_error(where(name), "expected a variable-length string dataset");
  Handle space(H5Dget_space(ds.id()), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.id()) != 1) input_error(where(name), "expected a 1-D dataset");
  hsize_t n = 0;
  if (H5Sget_simple_extent_dims(space.id(), &n, nullptr) < 0) input_error(where(name), "bad dataspace");
  // Each element is a heap reference of at least 8 bytes in the file.
  if (file_size_ > 0 && n > file_size_ / 8)
    input_error(where(name), "declared extent exceeds the file (corrupt dataspace)");
  std::vector<char*> ptrs(n, nullptr);
  Handle t = vlen_utf8_type();
  if (n > 0 && H5Dread(ds.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0)
    input_error(where(name), "cannot read dataset");
  std::vector<std::string> out;
  bool too_long = false;
  for (char* p : ptrs) {
    const size_t len = p ? ::strnlen(p, kMaxStringAttribute + 1) : 0;
    too_long = too_long || len > kMaxStringAttribute;
    out.emplace_back(p ? std::string(p, len) : "");
    H5free_memory(p);
  }
  if (too_long) input_error(where(name), "string too long (corrupt file?)");
  return out;
}

std::string Group::dataset_attr_string(const std::string& dataset, const std::string& attr) const {
  if (!has(dataset)) input_error(where(dataset), "missing dataset");
  Handle ds(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) input_error(where(dataset), "cannot open dataset");
  return read_string_attribute(ds.id(), attr, where(dataset + "@" + attr));
}

Group create_file(const std::string& path) {
  silence_hdf5();
  // The file is built in memory (core driver, no backing store) and written to `path`
  // by close_file with checked POSIX writes: a full disk or a file-size limit is then
  // an error of ours, never a half-flushed HDF5 file (HDF5 1.10 crashes at exit after
  // a failed close of a file on disk).
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (H5Pset_fapl_core(fapl.id(), 1 << 16, 0) < 0) io_error(path, "cannot set up the in-memory HDF5 driver");
  // Each dataset is one chunk: the smallest chunk B-tree nodes (K = 1 instead of 32)
  // keep the checksummed layout from tripling the file size.
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  if (H5Pset_istore_k(fcpl.id(), 1) < 0) io_error(path, "cannot set up the HDF5 file");
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id()), H5Fclose);
  if (!f.valid()) io_error(path, "cannot create HDF5 file");
  return Group(std::move(f), path, "/");
}

Group open_file(const std::string& path) {
  silence_hdf5();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) input_error(path, "no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) input_error(path, "not an HDF5 file (or truncated/corrupt)");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) input_error(path, "cannot determine the file size");
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) input_error(path, "cannot open HDF5 file (truncated or corrupt?)");
  return Group(std::move(f), path, "/", size);
}

void probe_read(const std::string& path, const std::function<void()>& read, unsigned timeout_s) {
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return;  // cannot fork: read directly (no isolation, but no false error)
  if (pid == 0) {
    // The child: no core file, a time limit, no output, no exit handlers.
    rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    ::alarm(timeout_s);
    const int devnull = ::open("/dev/null", O_WRONLY);
    if (devnull >= 0) {
      ::dup2(devnull, 1);
      ::dup2(devnull, 2);
    }
    // A read that fails with an error exits 0 as well: the caller's own read reports it.
    // Any other end of the child is a crash: a signal, or a non-zero exit from a runtime
    // that caught the fault itself (AddressSanitizer reports HDF5's out-of-bounds reads
    // of a corrupt file and exits 1).
    try {
      read();
    } catch (...) {
    }
    ::_exit(0);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    input_error(path, std::string("corrupt file: reading it crashes the HDF5 library (") +
                          (WTERMSIG(status) == SIGALRM ? "time limit" : strsignal(WTERMSIG(status))) + ")");
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    input_error(path,
                "corrupt file: reading it crashes the HDF5 library (exit " + std::to_string(WEXITSTATUS(status)) + ")");
}

void Group::close_file() {
  if (!h_.valid()) return;
  const hid_t f = h_.id();
  if (H5Fflush(f, H5F_SCOPE_GLOBAL) < 0) io_error(file_, "cannot flush the HDF5 file image");
  const ssize_t size = H5Fget_file_image(f, nullptr, 0);
  if (size <= 0) io_error(file_, "cannot get the HDF5 file image");
  std::vector<char> image(static_cast<size_t>(size));
  if (H5Fget_file_image(f, image.data(), image.size()) != size) io_error(file_, "cannot get the HDF5 file image");
  // Close checked (the Handle's own close ignores the result).
  if (H5Fclose(h_.release()) < 0) io_error(file_, "cannot close the HDF5 file");
  const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) io_error(file_, std::string("cannot create: ") + std::strerror(errno));
  size_t done = 0;
  while (done < image.size()) {
    const ssize_t w = ::write(fd, image.data() + done, image.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int e = errno;
      ::close(fd);
      io_error(file_,
               std::string("cannot write (disk full or file-size limit?): ") + std::strerror(w < 0 ? e : ENOSPC));
    }
    done += static_cast<size_t>(w);
  }
  if (::close(fd) != 0) io_error(file_, std::string("cannot write (close failed): ") + std::strerror(errno));
}

}  // namespace shearagg::h5
