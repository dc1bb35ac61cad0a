#include "dem/trajectory.hpp"

#include <cstdio>

#include "core/error.hpp"

namespace shearagg::dem {

TrajectoryWriter::TrajectoryWriter(const std::string& path, const Units& units, std::vector<int> origin)
    : path_(path), tmp_(path + ".tmp"), units_(units), origin_(std::move(origin)) {
  out_.open(tmp_);
  if (!out_) fail(ErrorKind::Io, "cannot write trajectory " + tmp_);
  out_.precision(9);  // before the first header: every frame's time with the same digits
  open_ = true;
}

TrajectoryWriter::~TrajectoryWriter() {
  if (open_) discard();
}

void TrajectoryWriter::frame(double t, std::int64_t steps, const std::vector<Vec3>& x, std::size_t contacts) {
  if (!open_ || steps == last_steps_) return;
  last_steps_ = steps;
  out_ << x.size() << "\n"
       << "Properties=species:S:1:pos:R:3:radius:R:1:origin:I:1 Time=" << t * units_.time
       << " time_unit=s length_unit=m contacts=" << contacts << "\n";
  for (size_t b = 0; b < x.size(); ++b)
    out_ << "P " << x[b].x() * units_.length << " " << x[b].y() * units_.length << " " << x[b].z() * units_.length
         << " " << units_.length << " " << origin_[b] << "\n";
}

void TrajectoryWriter::close() {
  if (!open_) return;
  out_.close();
  open_ = false;
  if (!out_) {
    std::remove(tmp_.c_str());
    fail(ErrorKind::Io, "writing trajectory " + tmp_ + " failed");
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_.c_str());
    fail(ErrorKind::Io, "cannot rename trajectory to " + path_);
  }
}

void TrajectoryWriter::discard() {
  if (out_.is_open()) out_.close();
  open_ = false;
  std::remove(tmp_.c_str());
}

}  // namespace shearagg::dem
