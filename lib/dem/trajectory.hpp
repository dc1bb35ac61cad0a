// Encounter trajectories for OVITO and ParaView (docs/dem.md "Trajectories"): extended
// XYZ, one frame per call, written to a temporary file beside the target and renamed
// into place by close(); discard() removes it (a failed encounter leaves nothing).
#pragma once
#include <fstream>
#include <string>
#include <vector>

#include "core/units.hpp"
#include "population/aggregate.hpp"

namespace shearagg::dem {

class TrajectoryWriter {
 public:
  // Opens `path`.tmp for writing (Error(Io) if it cannot). `origin`: 0/1 per particle.
  TrajectoryWriter(const std::string& path, const Units& units, std::vector<int> origin);
  ~TrajectoryWriter();
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  // One frame at internal time t; a frame for the step count of the last frame is not
  // repeated (rejected steps do not advance the count).
  void frame(double t, std::int64_t steps, const std::vector<Vec3>& x, std::size_t contacts);
  void close();    // Error(Io) if the stream failed or the rename fails
  void discard();  // removes the temporary file

 private:
  std::string path_, tmp_;
  Units units_;
  std::vector<int> origin_;
  std::ofstream out_;
  std::int64_t last_steps_ = -1;
  bool open_ = false;
};

}  // namespace shearagg::dem
