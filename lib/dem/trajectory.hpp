// Encounter trajectories (docs/formats.md "Trajectory", docs/dem.md "Trajectories"), in
// one of two formats chosen by the file extension:
//   .xyz, .extxyz      extended XYZ (OVITO, ASE): positions and radius in micrometres
//   .xdmf, .xmf, .h5   XDMF 3 + HDF5 pair X.xdmf / X.h5 (ParaView, VisIt, meshio): SI
// Frames are kept in memory (28 bytes per particle and frame) and written at
// close() through write_atomically (lib/core/atomic_file.hpp): nothing is on disk before
// the encounter has finished, so a failing or killed dem-encounter leaves no trajectory.
// The constructor checks that the target folder is writable, so that a trajectory that
// cannot be written stops the tool before the simulation rather than after it.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "contact/force_field.hpp"
#include "core/units.hpp"
#include "population/aggregate.hpp"

namespace shearagg::dem {

enum class TrajectoryFormat { Xyz, Xdmf };

// The format of a trajectory path by its extension; Error(Usage) naming the path for
// any other extension.
TrajectoryFormat trajectory_format(const std::string& path);
// Every file written for `path`: {path} (XYZ) or {X.xdmf, X.h5} (XDMF, whichever of the
// two was named). Empty path: none.
std::vector<std::string> trajectory_files(const std::string& path);

class TrajectoryWriter {
 public:
  // `origin`: 0/1 per particle (aggregate i or j); `aggregate_ids`: the ids of i and j
  // (-1: none, e.g. j in single-aggregate mode). Error(Usage) for an unknown extension,
  // Error(Io) if a file of the trajectory cannot be created in its folder.
  TrajectoryWriter(const std::string& path, const Units& units, std::vector<int> origin,
                   std::array<std::int64_t, 2> aggregate_ids = {-1, -1});
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  // One frame at internal time t (1/gammadot) after `steps` accepted steps, with the
  // contact graph (global particle indices). A frame at a time not later than the last
  // frame's is not recorded: rejected steps do not advance the time, and an integrator
  // that hands over to another one starts where the first stopped.
  void frame(double t, std::int64_t steps, const std::vector<Vec3>& x, const contact::ContactSet& contacts);
  std::size_t frames() const { return time_.size(); }
  // Writes the file(s); Error(Io) if that fails (then none of them is left behind).
  void close();
  void discard();  // drops the frames; nothing is written

 private:
  void write_xyz(const std::string& tmp) const;
  void write_h5(const std::string& tmp) const;
  std::string xdmf_text(const std::string& h5_name) const;

  TrajectoryFormat format_;
  std::string path_, h5_path_, xdmf_path_;
  Units units_;
  std::vector<int> origin_;
  std::array<std::int64_t, 2> ids_;
  // Per frame: internal time, accepted steps, contacts; positions (internal units) and
  // bond counts of every particle.
  std::vector<double> time_;
  std::vector<std::int64_t> steps_, contacts_;
  std::vector<std::vector<Vec3>> x_;
  std::vector<std::vector<std::int32_t>> bonds_;
  bool open_ = false;
};

}  // namespace shearagg::dem
