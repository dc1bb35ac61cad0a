#include "dem/trajectory.hpp"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/formats.hpp"
#include "core/version.hpp"
#include "io/h5.hpp"

namespace shearagg::dem {

namespace fs = std::filesystem;

namespace {

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string replace_extension(const std::string& path, const std::string& ext) {
  return fs::path(path).replace_extension(ext).string();
}

// Error(Io) naming `path` unless a file can be created in its folder (probed by
// creating and removing an empty file: permission bits alone say nothing for root or
// for a read-only file system).
void check_writable(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    fail(ErrorKind::Io, "cannot write trajectory " + path + ": folder " + dir.string() + " does not exist");
  if (fs::is_directory(target, ec)) fail(ErrorKind::Io, "cannot write trajectory " + path + ": it is a folder");
  const fs::path probe = dir / ("." + target.filename().string() + ".probe." + std::to_string(::getpid()));
  {
    std::ofstream out(probe);
    if (!out) fail(ErrorKind::Io, "cannot write trajectory " + path + ": folder " + dir.string() + " is not writable");
  }
  fs::remove(probe, ec);
}

std::string xml_escape(const std::string& s) {
  std::string r;
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

// Zero-padded to six digits, or to the digits of the largest index beyond that.
std::string frame_name(std::size_t k, std::size_t n_frames) {
  std::size_t width = 6;
  for (std::size_t m = n_frames; m >= 1000000; m /= 10) ++width;
  std::string s = std::to_string(k);
  return std::string(width > s.size() ? width - s.size() : 0, '0') + s;
}

}  // namespace

TrajectoryFormat trajectory_format(const std::string& path) {
  const std::string e = lower_extension(path);
  if (e == ".xyz" || e == ".extxyz") return TrajectoryFormat::Xyz;
  if (e == ".xdmf" || e == ".xmf" || e == ".h5") return TrajectoryFormat::Xdmf;
  fail(ErrorKind::Usage, "--trajectory " + path + ": unknown extension '" + e +
                             "' (.xyz or .extxyz: extended XYZ; .xdmf, .xmf or .h5: XDMF + HDF5)");
}

std::vector<std::string> trajectory_files(const std::string& path) {
  if (path.empty()) return {};
  if (trajectory_format(path) == TrajectoryFormat::Xyz) return {path};
  const std::string e = lower_extension(path);
  if (e == ".h5") return {replace_extension(path, ".xdmf"), path};
  return {path, replace_extension(path, ".h5")};
}

TrajectoryWriter::TrajectoryWriter(const std::string& path, const Units& units, std::vector<int> origin,
                                   std::array<std::int64_t, 2> aggregate_ids)
    : format_(trajectory_format(path)), path_(path), units_(units), origin_(std::move(origin)), ids_(aggregate_ids) {
  if (format_ == TrajectoryFormat::Xdmf) {
    const auto files = trajectory_files(path);
    xdmf_path_ = files[0];
    h5_path_ = files[1];
    // The XDMF file names the HDF5 file as "name.h5:/dataset".
    if (fs::path(h5_path_).filename().string().find(':') != std::string::npos)
      fail(ErrorKind::Usage, "--trajectory " + path + ": the HDF5 file name must not contain ':'");
  }
  for (const auto& f : trajectory_files(path)) check_writable(f);
  open_ = true;
}

void TrajectoryWriter::frame(double t, std::int64_t steps, const std::vector<Vec3>& x,
                             const contact::ContactSet& contacts) {
  if (!open_ || (!time_.empty() && !(t > time_.back()))) return;
  SHEARAGG_CHECK(x.size() == origin_.size(), "trajectory frame with another particle count");
  std::vector<std::int32_t> bonds(x.size(), 0);
  for (const auto& c : contacts.pairs()) {
    ++bonds.at(static_cast<std::size_t>(c.a));
    ++bonds.at(static_cast<std::size_t>(c.b));
  }
  time_.push_back(t);
  steps_.push_back(steps);
  contacts_.push_back(static_cast<std::int64_t>(contacts.size()));
  x_.push_back(x);
  bonds_.push_back(std::move(bonds));
}

void TrajectoryWriter::write_xyz(const std::string& tmp) const {
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) fail(ErrorKind::Io, "cannot write trajectory " + tmp);
  const double um = units_.length * 1e6;  // micrometres per internal length
  for (std::size_t k = 0; k < time_.size(); ++k) {
    std::fprintf(f,
                 "%zu\nProperties=species:S:1:pos:R:3:radius:R:1:id:I:1:origin:I:1:aggregate:I:1:bonds:I:1 "
                 "Time=%.9e time_unit=s gammadot_t=%.9e length_unit=um steps=%lld contacts=%lld pbc=\"F F F\"\n",
                 origin_.size(), time_[k] * units_.time, time_[k], static_cast<long long>(steps_[k]),
                 static_cast<long long>(contacts_[k]));
    for (std::size_t b = 0; b < origin_.size(); ++b) {
      const Vec3& p = x_[k][b];
      std::fprintf(f, "X %.10g %.10g %.10g %.10g %zu %d %lld %d\n", p.x() * um, p.y() * um, p.z() * um, um, b,
                   origin_[b], static_cast<long long>(ids_[static_cast<std::size_t>(origin_[b] != 0)]),
                   static_cast<int>(bonds_[k][b]));
    }
  }
  const bool ok = !std::ferror(f);
  if (std::fclose(f) != 0 || !ok) fail(ErrorKind::Io, "error while writing trajectory " + tmp);
}

void TrajectoryWriter::write_h5(const std::string& tmp) const {
  const std::size_t n = origin_.size(), nf = time_.size();
  h5::Group root = h5::create_file(tmp);
  root.set_attr("format", "shearagg-trajectory");
  root.set_attr("format_version", formats::kTrajectory);
  root.set_attr("program", std::string("shearagg ") + kVersion);
  root.set_attr("radius", units_.length);
  root.set_attr("radius_unit", "m");
  root.set_attr("shear_rate", 1.0 / units_.time);
  root.set_attr("shear_rate_unit", "1/s");
  root.set_attr("viscosity", units_.force * units_.time / (6.0 * M_PI * units_.length * units_.length));
  root.set_attr("viscosity_unit", "Pa s");
  root.set_attr("input_i", ids_[0]);
  root.set_attr("input_j", ids_[1]);
  std::vector<std::int64_t> id(n), origin(n), aggregate(n), connectivity(n);
  std::vector<double> radius(n, units_.length);
  for (std::size_t b = 0; b < n; ++b) {
    id[b] = connectivity[b] = static_cast<std::int64_t>(b);
    origin[b] = origin_[b];
    aggregate[b] = ids_[static_cast<std::size_t>(origin_[b] != 0)];
  }
  root.write("particle_id", id, {n});
  root.write("origin", origin, {n});
  root.write("aggregate", aggregate, {n});
  root.write("radius", radius, {n}, "m");
  root.write("connectivity", connectivity, {n, 1});
  std::vector<double> t_si(nf);
  for (std::size_t k = 0; k < nf; ++k) t_si[k] = time_[k] * units_.time;
  root.write("time", t_si, {nf}, "s");
  root.write("gammadot_t", time_, {nf}, "1");
  root.write("steps", steps_, {nf});
  root.write("contacts", contacts_, {nf});
  {
    const h5::Group frames = root.create_group("frames");
    for (std::size_t k = 0; k < nf; ++k) {
      const h5::Group g = frames.create_group(frame_name(k, nf));
      std::vector<double> pos(3 * n);
      for (std::size_t b = 0; b < n; ++b)
        for (int c = 0; c < 3; ++c) pos[3 * b + static_cast<std::size_t>(c)] = x_[k][b][c] * units_.length;
      g.write("position", pos, {n, 3}, "m");
      g.write("bonds", std::vector<std::int64_t>(bonds_[k].begin(), bonds_[k].end()), {n});
    }
  }
  root.close_file();  // the file is built in memory: this writes it, checked (lib/io/h5.hpp)
}

std::string TrajectoryWriter::xdmf_text(const std::string& h5_name) const {
  const std::size_t n = origin_.size(), nf = time_.size();
  const std::string file = xml_escape(h5_name), N = std::to_string(n);
  auto item = [&](const std::string& dims, const char* type, const std::string& dataset) {
    return "<DataItem Dimensions=\"" + dims + "\" NumberType=\"" + type + "\" Precision=\"8\" Format=\"HDF\">" + file +
           ":" + dataset + "</DataItem>";
  };
  auto attribute = [&](const char* name, const char* kind, const std::string& dims, const char* type,
                       const std::string& dataset) {
    return std::string("        <Attribute Name=\"") + name + "\" AttributeType=\"" + kind + "\" Center=\"Node\">" +
           item(dims, type, dataset) + "</Attribute>\n";
  };
  std::string s =
      "<?xml version=\"1.0\" ?>\n"
      "<!-- shearagg encounter trajectory (docs/formats.md \"Trajectory\"): one grid per frame, particles as\n"
      "     points (SI: m, Time in s); point data radius, particle_id, origin (0: aggregate i, 1: j),\n"
      "     aggregate (its id), bonds (contacts of the particle), position. Data in " +
      file +
      ". -->\n"
      "<Xdmf Version=\"3.0\">\n  <Domain>\n"
      "    <Grid Name=\"encounter\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < nf; ++k) {
    const std::string fr = "/frames/" + frame_name(k, nf);
    char tv[40];
    std::snprintf(tv, sizeof tv, "%.9e", time_[k] * units_.time);
    s += "      <Grid Name=\"frame_" + frame_name(k, nf) + "\" GridType=\"Uniform\">\n";
    s += std::string("        <Time Value=\"") + tv + "\"/>\n";
    s += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + N + "\" NodesPerElement=\"1\">" +
         item(N + " 1", "Int", "/connectivity") + "</Topology>\n";
    s += "        <Geometry GeometryType=\"XYZ\">" + item(N + " 3", "Float", fr + "/position") + "</Geometry>\n";
    s += attribute("radius", "Scalar", N, "Float", "/radius");
    s += attribute("particle_id", "Scalar", N, "Int", "/particle_id");
    s += attribute("origin", "Scalar", N, "Int", "/origin");
    s += attribute("aggregate", "Scalar", N, "Int", "/aggregate");
    s += attribute("bonds", "Scalar", N, "Int", fr + "/bonds");
    s += attribute("position", "Vector", N + " 3", "Float", fr + "/position");
    s += "      </Grid>\n";
  }
  s += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return s;
}

void TrajectoryWriter::close() {
  if (!open_) return;
  open_ = false;
  if (format_ == TrajectoryFormat::Xyz) {
    write_atomically(path_, [&](const std::string& tmp) { write_xyz(tmp); });
    return;
  }
  write_atomically(h5_path_, [&](const std::string& tmp) { write_h5(tmp); });
  try {
    write_text_atomically(xdmf_path_, xdmf_text(fs::path(h5_path_).filename().string()));
  } catch (...) {
    std::error_code ec;
    fs::remove(h5_path_, ec);  // not one file of the pair without the other
    throw;
  }
}

void TrajectoryWriter::discard() {
  open_ = false;
  time_.clear();
  steps_.clear();
  contacts_.clear();
  x_.clear();
  bonds_.clear();
}

}  // namespace shearagg::dem
