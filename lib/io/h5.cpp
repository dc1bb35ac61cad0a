#include "io/h5.hpp"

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
  H5Sget_simple_extent_dims(space.id(), shape.data(), nullptr);
  hsize_t n = 1;
  for (auto s : shape) n *= s;
  std::vector<T> out(n);
  if (n > 0 && H5Dread(ds.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    input_error(g.where(name), "cannot read dataset (truncated or corrupt file?)");
  if (shape_out) *shape_out = shape;
  return out;
}

}  // namespace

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
  return Group(std::move(g), file_, path_ == "/" ? "/" + name : path_ + "/" + name);
}

Group Group::open_group(const std::string& name) const {
  if (!has(name)) input_error(where(name), "missing group");
  Handle g(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) input_error(where(name), "cannot open group");
  return Group(std::move(g), file_, path_ == "/" ? "/" + name : path_ + "/" + name);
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
std::string read_string_attribute(hid_t obj, const std::string& name, const std::string& where) {
  if (H5Aexists(obj, name.c_str()) <= 0) input_error(where, "missing attribute");
  Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle ftype(H5Aget_type(a.id()), H5Tclose);
  if (H5Tget_class(ftype.id()) != H5T_STRING) input_error(where, "expected a string attribute");
  if (H5Tis_variable_str(ftype.id()) > 0) {
    Handle t = vlen_utf8_type();
    char* p = nullptr;
    if (H5Aread(a.id(), t.id(), &p) < 0) input_error(where, "cannot read attribute");
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  size_t n = H5Tget_size(ftype.id());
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
  if (!has_attr(name)) input_error(where("@" + name), "missing attribute");
  Handle a(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle ftype(H5Aget_type(a.id()), H5Tclose);
  H5T_class_t c = H5Tget_class(ftype.id());
  if (c != H5T_FLOAT && c != H5T_INTEGER) input_error(where("@" + name), "expected a numeric attribute");
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) input_error(where("@" + name), "cannot read attribute");
  return v;
}

std::int64_t Group::attr_int(const std::string& name) const {
  if (!has_attr(name)) input_error(where("@" + name), "missing attribute");
  Handle a(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose);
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
  Handle ftype(H5Dget_type(ds.id()), H5Tclose);
  if (H5Tget_class(ftype.id()) != H5T_STRING || H5Tis_variable_str(ftype.id()) <= 0)
    input_error(where(name), "expected a variable-length string dataset");
  Handle space(H5Dget_space(ds.id()), H5Sclose);
  if (H5Sget_simple_extent_ndims(space.id()) != 1) input_error(where(name), "expected a 1-D dataset");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.id(), &n, nullptr);
  std::vector<char*> ptrs(n, nullptr);
  Handle t = vlen_utf8_type();
  if (n > 0 && H5Dread(ds.id(), t.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()) < 0)
    input_error(where(name), "cannot read dataset");
  std::vector<std::string> out;
  for (char* p : ptrs) {
    out.emplace_back(p ? p : "");
    H5free_memory(p);
  }
  return out;
}

std::string Group::dataset_attr_string(const std::string& dataset, const std::string& attr) const {
  if (!has(dataset)) input_error(where(dataset), "missing dataset");
  Handle ds(H5Dopen2(id(), dataset.c_str(), H5P_DEFAULT), H5Dclose);
  return read_string_attribute(ds.id(), attr, where(dataset + "@" + attr));
}

Group create_file(const std::string& path) {
  silence_hdf5();
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) io_error(path, "cannot create HDF5 file");
  return Group(std::move(f), path, "/");
}

Group open_file(const std::string& path) {
  silence_hdf5();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) input_error(path, "no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    input_error(path, "not an HDF5 file (or truncated/corrupt)");
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) input_error(path, "cannot open HDF5 file (truncated or corrupt?)");
  return Group(std::move(f), path, "/");
}

}  // namespace shearagg::h5
