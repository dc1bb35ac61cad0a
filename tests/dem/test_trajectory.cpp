// The trajectory writer (lib/dem/trajectory.cpp): the frame rule (no repeated frame after a
// rejected step or a hand-over, every frame's time with the same digits), the two formats
// chosen by extension, nothing on disk before close() or after a failure, and the checks
// dem-encounter makes before it simulates. The readers' side (meshio, ASE) is
// test_trajectory_readers.py; ParaView's is tools/check-paraview.py (docs/formats.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "core/error.hpp"
#include "dem/trajectory.hpp"
#include "io/h5.hpp"
#include "tool_runner.hpp"

using namespace shearagg;
using shearagg::testing::count_files;
using shearagg::testing::run_tool;
using shearagg::testing::scratch_dir;
using shearagg::testing::slurp;
namespace fs = std::filesystem;

namespace {

const Units kUnits = Units::from_physical(5e-7, 10.0, 1e-3);

contact::ContactSet bonded(int a, int b) {
  contact::ContactSet c;
  contact::ContactPair p;
  p.a = a;
  p.b = b;
  c.insert(p);
  return c;
}

// Three particles; frames at t = 0 (twice: a rejected first step), 0.5 (twice: a
// hand-over between integrators), 1.25; particles 0 and 1 bonded from t = 0.5.
void write_frames(dem::TrajectoryWriter& w) {
  std::vector<Vec3> x = {Vec3::Zero(), Vec3(2, 0, 0), Vec3(0, 4, -6)};
  w.frame(0.0, 0, x, {});
  w.frame(0.0, 0, x, {});
  x[2] = Vec3(0, 4, -5);
  w.frame(0.5, 7, x, bonded(0, 1));
  w.frame(0.5, 0, x, bonded(0, 1));
  x[2] = Vec3(0, 4, -4);
  w.frame(1.25, 9, x, bonded(0, 1));
}

}  // namespace

TEST(Trajectory, FormatFromTheExtension) {
  EXPECT_EQ(dem::trajectory_format("a/t.xyz"), dem::TrajectoryFormat::Xyz);
  EXPECT_EQ(dem::trajectory_format("t.EXTXYZ"), dem::TrajectoryFormat::Xyz);
  EXPECT_EQ(dem::trajectory_format("t.xdmf"), dem::TrajectoryFormat::Xdmf);
  EXPECT_EQ(dem::trajectory_files("d/t.xdmf"), (std::vector<std::string>{"d/t.xdmf", "d/t.h5"}));
  EXPECT_EQ(dem::trajectory_files("d/t.h5"), (std::vector<std::string>{"d/t.xdmf", "d/t.h5"}));
  EXPECT_EQ(dem::trajectory_files("t.xyz"), (std::vector<std::string>{"t.xyz"}));
  EXPECT_TRUE(dem::trajectory_files("").empty());
  try {
    dem::trajectory_format("t.txt");
    FAIL() << ".txt accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Usage);
    EXPECT_NE(std::string(e.what()).find("t.txt"), std::string::npos) << e.what();
  }
}

TEST(Trajectory, XyzOneFramePerTimeSameDigitsMicrometresSpeciesX) {
  const std::string d = scratch_dir("traj-xyz");
  const std::string path = d + "/t.xyz";
  {
    dem::TrajectoryWriter w(path, kUnits, {0, 0, 1}, {11, 12});
    write_frames(w);
    EXPECT_EQ(w.frames(), 3u);
    EXPECT_EQ(count_files(d), 0) << "nothing on disk before close()";
    w.close();
  }
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> headers, rows;
  while (std::getline(in, line)) {
    if (line.rfind("Properties=", 0) == 0)
      headers.push_back(line);
    else if (line.rfind("X ", 0) == 0)
      rows.push_back(line);
  }
  ASSERT_EQ(headers.size(), 3u);
  ASSERT_EQ(rows.size(), 9u);
  // Every frame's time in s with ten significant digits (the first one too), its unit,
  // the dimensionless time and the length unit.
  const std::regex time_re(R"( Time=(-?\d\.\d{9}e[+-]\d\d) time_unit=s gammadot_t=(\S+) length_unit=um )");
  const char* expect_t[] = {"0.000000000e+00", "5.000000000e-02", "1.250000000e-01"};
  for (std::size_t k = 0; k < 3; ++k) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(headers[k], m, time_re)) << headers[k];
    EXPECT_EQ(m[1].str(), expect_t[k]);
  }
  // Positions and radius in micrometres (a = 0.5 um), id, origin, aggregate id, bonds.
  EXPECT_EQ(rows[1], "X 1 0 0 0.5 1 0 11 0");
  EXPECT_EQ(rows[5], "X 0 2 -2.5 0.5 2 1 12 0");
  EXPECT_EQ(rows[6], "X 0 0 0 0.5 0 0 11 1");
  fs::remove_all(d);
}

TEST(Trajectory, XdmfPairReadsBack) {
  const std::string d = scratch_dir("traj-xdmf");
  {
    dem::TrajectoryWriter w(d + "/t.h5", kUnits, {0, 0, 1}, {11, 12});  // either name gives the pair
    write_frames(w);
    w.close();
  }
  ASSERT_TRUE(fs::exists(d + "/t.xdmf"));
  const h5::Group f = h5::open_file(d + "/t.h5");
  EXPECT_EQ(f.attr_string("format"), "shearagg-trajectory");
  EXPECT_DOUBLE_EQ(f.attr_double("radius"), 5e-7);
  EXPECT_DOUBLE_EQ(f.attr_double("viscosity"), 1e-3);
  const auto t = f.read_doubles("time");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_DOUBLE_EQ(t[1], 0.05);
  EXPECT_DOUBLE_EQ(t[2], 0.125);
  EXPECT_EQ(f.read_ints("aggregate"), (std::vector<std::int64_t>{11, 11, 12}));
  EXPECT_EQ(f.dataset_attr_string("radius", "unit"), "m");
  const h5::Group last = f.open_group("frames").open_group("000002");
  std::vector<hsize_t> shape;
  const auto x = last.read_doubles("position", &shape);
  EXPECT_EQ(shape, (std::vector<hsize_t>{3, 3}));
  EXPECT_DOUBLE_EQ(x[3], 1e-6);   // particle 1 at x = 2 a
  EXPECT_DOUBLE_EQ(x[8], -2e-6);  // particle 2 at z = -4 a
  EXPECT_EQ(last.read_ints("bonds"), (std::vector<std::int64_t>{1, 1, 0}));
  // One grid per frame, data referenced relative to the XDMF file.
  const std::string xdmf = slurp(d + "/t.xdmf");
  std::size_t grids = 0;
  for (auto p = xdmf.find("GridType=\"Uniform\""); p != std::string::npos; p = xdmf.find("GridType=\"Uniform\"", p + 1))
    ++grids;
  EXPECT_EQ(grids, 3u);
  EXPECT_NE(xdmf.find(">t.h5:/frames/000002/position<"), std::string::npos);
  EXPECT_EQ(xdmf.find(d), std::string::npos) << "absolute path in the XDMF file";
  fs::remove_all(d);
}

TEST(Trajectory, DiscardOrNoCloseLeavesNothing) {
  const std::string d = scratch_dir("traj-discard");
  {
    dem::TrajectoryWriter w(d + "/t.xdmf", kUnits, {0, 0, 1});
    write_frames(w);
    w.discard();
    w.close();  // after discard: a no-op
  }
  {
    dem::TrajectoryWriter w(d + "/t.xyz", kUnits, {0, 0, 1});
    write_frames(w);
  }  // destroyed without close(): an exception unwound the simulation
  EXPECT_EQ(count_files(d), 0);
  fs::remove_all(d);
}

TEST(Trajectory, UnwritableTargetFailsAtConstruction) {
  const std::string d = scratch_dir("traj-unwritable");
  for (const std::string& p : {d + "/missing/t.xyz", d + "/missing/t.xdmf"}) {
    try {
      dem::TrajectoryWriter w(p, kUnits, {0});
      FAIL() << p << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Io);
      EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
    }
  }
  fs::create_directory(d + "/t.h5");  // the XDMF pair's data file would be a folder
  EXPECT_THROW(dem::TrajectoryWriter(d + "/t.xdmf", kUnits, {0}), Error);
  fs::remove_all(d);
}

// dem-encounter: a failing encounter leaves no trajectory; an unwritable trajectory or one
// whose data file is the result stops it before the simulation.
TEST(TrajectoryTool, ChecksBeforeTheRunAndLeavesNothingOnFailure) {
  const std::string d = scratch_dir("traj-tool");
  std::ofstream(d + "/run.json") << R"({"config_version": 1, "seed": 4, "system": {"n0": 6}, "dem": {"max_steps": 3}})";
  ASSERT_EQ(run_tool("population-update", "--init --config run.json --out s0.h5", d).code, 0);
  ASSERT_EQ(run_tool("mc-schedule", "--config run.json --snapshot s0.h5 --out e0.json", d).code, 0);
  const std::string base = "--quiet --config run.json --snapshot s0.h5 --event e0.json ";
  // max_steps = 3: a numerical failure after the first frames were recorded.
  auto r = run_tool("dem-encounter", base + "--out r0.h5 --trajectory t.xdmf --stride 1", d);
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_FALSE(fs::exists(d + "/t.xdmf"));
  EXPECT_FALSE(fs::exists(d + "/t.h5"));
  r = run_tool("dem-encounter", base + "--out r0.h5 --trajectory t.xyz --stride 1", d);
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_FALSE(fs::exists(d + "/t.xyz"));
  EXPECT_EQ(count_files(d), 4) << "run.json, s0.h5, e0.json, r0.h5.failed.json";
  // Exit 7 from the folder check, before the simulation: the failure above would be 5.
  r = run_tool("dem-encounter", base + "--out r0.h5 --trajectory nowhere/t.xdmf", d);
  EXPECT_EQ(r.code, 7) << r.err;
  EXPECT_EQ(r.err.rfind("dem-encounter: cannot write trajectory nowhere/t.xdmf: folder nowhere does not exist", 0), 0u)
      << r.err;
  // t.xdmf's data file is t.h5: the result's name.
  r = run_tool("dem-encounter", base + "--out t.h5 --trajectory t.xdmf", d);
  EXPECT_EQ(r.code, 2) << r.err;
  r = run_tool("dem-encounter", base + "--out r0.h5 --trajectory t.vtk", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("unknown extension '.vtk'"), std::string::npos) << r.err;
  fs::remove_all(d);
}
