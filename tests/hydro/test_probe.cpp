// stokes-probe: the real executable (exit codes, JSON out) and its library core.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "hydro/probe.hpp"
#include "tool_runner.hpp"

using nlohmann::json;
using shearagg::testing::run_tool;
using shearagg::testing::scratch_dir;

namespace {
void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

// One sphere at y = 2 in u = gdot y e_z (internal units, gdot = 1): it moves at (0,0,2),
// spins at 1/2 about x, and has S_yz = (10/3) pi mu a^3 gdot = 5/9 (mu = 1/(6 pi)).
TEST(StokesProbe, SingleSphereByHand) {
  const std::string dir = scratch_dir("stokes-probe");
  write(dir + "/in.json", R"({"positions": [[0, 2, 0]], "shear_rate": 1.0})");
  const auto r = run_tool("stokes-probe", "in.json -o out.json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(dir + "/out.json");
  const json out = json::parse(in);
  EXPECT_NEAR(out["velocities"][0][2].get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(out["velocities"][0][0].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(out["angular_velocities"][0][0].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(out["stresslets"][0][1][2].get<double>(), 5.0 / 9.0, 1e-12);
  EXPECT_NEAR(out["stresslets"][0][0][0].get<double>(), 0.0, 1e-12);
}

TEST(StokesProbe, ErrorsAndFlags) {
  const std::string dir = scratch_dir("stokes-probe-err");
  EXPECT_EQ(run_tool("stokes-probe", "--help", dir).code, 0);
  const auto v = run_tool("stokes-probe", "--version", dir);
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("shearagg"), std::string::npos);
  write(dir + "/empty.json", R"({"positions": []})");
  auto r = run_tool("stokes-probe", "empty.json", dir);
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err.rfind("stokes-probe: ", 0), 0u) << r.err;
  write(dir + "/overlap.json", R"({"positions": [[0,0,0],[1,0,0]]})");
  EXPECT_EQ(run_tool("stokes-probe", "overlap.json", dir).code, 5);
  write(dir + "/nan.json", R"({"positions": [[0,0,0],[1e400,0,0]]})");
  EXPECT_NE(run_tool("stokes-probe", "nan.json", dir).code, 0);
  write(dir + "/bad.json", R"({"positions": [[0,0,0]], "forces": [[1,2]]})");
  EXPECT_EQ(run_tool("stokes-probe", "bad.json", dir).code, 3);
  write(dir + "/broken.json", "{positions");
  EXPECT_EQ(run_tool("stokes-probe", "broken.json", dir).code, 3);
  EXPECT_EQ(run_tool("stokes-probe", "missing.json", dir).code, 3);
  EXPECT_EQ(run_tool("stokes-probe", "--no-such-flag", dir).code, 2);
}

// Rigid doublet along x (the vorticity axis): it spins with the fluid about x; the
// group reference point is the centroid and every particle moves with the group.
TEST(StokesProbe, RigidGroupOutput) {
  const json in = json::parse(R"({"positions": [[0,0,0],[2.0002,0,0]], "groups": [[0,1]], "shear_rate": 2.0})");
  const json out = shearagg::hydro::run_probe(in);
  ASSERT_EQ(out["groups"].size(), 1u);
  const json& g = out["groups"][0];
  EXPECT_NEAR(g["reference_point"][0].get<double>(), 1.0001, 1e-12);
  // by symmetry (axis along the vorticity, centroid on y = 0): no translation, spin
  // exactly omega_inf = gdot/2 about x (a body of revolution about x spins freely)
  EXPECT_NEAR(g["velocity"][2].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(g["angular_velocity"][0].get<double>(), 1.0, 1e-10);
  EXPECT_NEAR(out["angular_velocities"][1][0].get<double>(), 1.0, 1e-10);
  EXPECT_THROW(shearagg::hydro::run_probe(json::parse(R"({"positions": [[0,0,0]], "params": {"radiuss": 1}})")),
               shearagg::Error);
}
