// dem-encounter as a user runs it: the Stokesian model on a real event, the
// trajectory file, the single-aggregate mode, and a numerical failure (exit code 5,
// failure dump written, no result file).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "population/encounter.hpp"
#include "population/snapshot_io.hpp"
#include "tool_runner.hpp"

using shearagg::testing::run_tool;
namespace fs = std::filesystem;

namespace {
struct Dir {
  std::string d;
  explicit Dir(const std::string& name, const std::string& config) : d(shearagg::testing::scratch_dir(name)) {
    std::ofstream(d + "/run.json") << config;
    EXPECT_EQ(run_tool("population-update", "--init --config run.json --out s0.h5", d).code, 0);
    EXPECT_EQ(run_tool("mc-schedule", "--config run.json --snapshot s0.h5 --out e0.json", d).code, 0);
  }
  ~Dir() { fs::remove_all(d); }
};
}  // namespace

TEST(DemTool, StokesianEncounterWithTrajectory) {
  Dir t("dem-tool",
        R"({"config_version": 1, "population": "B", "seed": 4, "system": {"n0": 6}, "dem": {"n_rot": 0.5}})");
  auto r = run_tool(
      "dem-encounter",
      "--quiet --config run.json --snapshot s0.h5 --event e0.json --out r0.h5 --trajectory r0.xyz --stride 50", t.d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto res = shearagg::read_encounter(t.d + "/r0.h5");
  EXPECT_EQ(res.model, "stokesian");
  EXPECT_EQ(res.integrator, "implicit");
  int n = 0;
  for (const auto& a : res.aggregates) n += a.size();
  EXPECT_EQ(n, 2);  // two monomers in, two particles out
  EXPECT_GT(res.n_steps, 0);
  // Extended XYZ: frames of "2", a Properties= comment line, 2 particle lines.
  std::ifstream xyz(t.d + "/r0.xyz");
  std::string line;
  int lines = 0, frames = 0;
  while (std::getline(xyz, line)) {
    ++lines;
    if (line.rfind("Properties=species:S:1:pos:R:3", 0) == 0) ++frames;
  }
  EXPECT_GE(frames, 2);
  EXPECT_EQ(lines, 4 * frames);
  // The result feeds population-update.
  EXPECT_EQ(run_tool("population-update",
                     "--config run.json --snapshot s0.h5 --event e0.json --encounter r0.h5 --out s1.h5", t.d)
                .code,
            0);
  // Single-aggregate mode on an aggregate of the new snapshot.
  const auto pop = shearagg::read_population(t.d + "/s1.h5");
  const std::int64_t id = pop.aggregates[0].id;
  auto s = run_tool("dem-encounter",
                    "--quiet --single --aggregate-id " + std::to_string(id) +
                        " --duration 1 --config run.json --snapshot s1.h5 --out single.h5",
                    t.d);
  ASSERT_EQ(s.code, 0) << s.err;
  // The fields docs/formats.md ("Single-aggregate results") documents.
  const auto one = shearagg::read_encounter(t.d + "/single.h5");
  EXPECT_EQ(one.outcome, "miss");
  EXPECT_EQ(one.model, "stokesian-single");
  EXPECT_EQ(one.integrator, "implicit");
  EXPECT_EQ(one.event_index, -1);
  EXPECT_EQ(one.input_i, id);
  EXPECT_EQ(one.input_j, -1);
  ASSERT_EQ(one.aggregates.size(), 1u);
  EXPECT_EQ(one.aggregates[0].id, id) << "a whole aggregate keeps its id";
  EXPECT_EQ(one.snapshot_digest, "");
  EXPECT_EQ(one.event_digest, "");
  EXPECT_FALSE(one.config_digest.empty());
  EXPECT_NEAR(one.simulated_time, 1.0, 1e-12) << "--duration 1 (1/gammadot)";
  EXPECT_GT(one.n_steps, 0);
  // It belongs to no event: population-update refuses it.
  ASSERT_EQ(run_tool("mc-schedule", "--config run.json --snapshot s1.h5 --out e1.json", t.d).code, 0);
  const auto refused = run_tool("population-update",
                                "--config run.json --snapshot s1.h5 --event e1.json --encounter "
                                "single.h5 --out s2.h5",
                                t.d);
  EXPECT_EQ(refused.code, 6) << refused.err;
  EXPECT_NE(refused.err.find("single.h5"), std::string::npos) << refused.err;
  // A snapshot made with another configuration is refused (exit 6), as by the other modes.
  std::ofstream(t.d + "/other.json") << R"({"config_version": 1, "population": "B", "seed": 5, "system": {"n0": 6}})";
  s = run_tool("dem-encounter",
               "--quiet --single --aggregate-id " + std::to_string(id) +
                   " --duration 1 --config other.json --snapshot s1.h5 --out single2.h5",
               t.d);
  EXPECT_EQ(s.code, 6) << s.err;
  EXPECT_NE(s.err.find("s1.h5"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(t.d + "/single2.h5"));
}

TEST(DemTool, NumericalFailureExitsFiveWithADumpAndNoResult) {
  Dir t("dem-tool-fail", R"({"config_version": 1, "seed": 4, "system": {"n0": 6}, "dem": {"max_steps": 3}})");
  auto r = run_tool("dem-encounter", "--quiet --config run.json --snapshot s0.h5 --event e0.json --out r0.h5", t.d);
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_EQ(r.err.rfind("dem-encounter: numerical failure", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("max_steps"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(t.d + "/r0.h5"));
  EXPECT_TRUE(fs::exists(t.d + "/r0.h5.failed.json"));
}

TEST(DemTool, CheckpointOptions) {
  // --checkpoint on a population-B event (docs/dem.md "Legs and checkpoints"): the result
  // is the same bytes as without it, the file is gone afterwards; a checkpoint of another
  // encounter or a malformed one is refused naming the file; --checkpoint is for events.
  Dir t("dem-tool-checkpoint", R"({"config_version": 1, "population": "B", "seed": 4, "system": {"n0": 6}})");
  ASSERT_EQ(run_tool("dem-encounter", "--quiet --config run.json --snapshot s0.h5 --event e0.json --out a.h5", t.d).code,
            0);
  auto r = run_tool("dem-encounter",
                    "--quiet --config run.json --snapshot s0.h5 --event e0.json --out b.h5 --checkpoint ck.json "
                    "--checkpoint-every 0",
                    t.d);
  ASSERT_EQ(r.code, 0) << r.err;
  auto bytes = [&](const std::string& f) {
    std::ifstream in(t.d + "/" + f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_EQ(bytes("a.h5"), bytes("b.h5"));
  EXPECT_FALSE(fs::exists(t.d + "/ck.json")) << "the checkpoint is removed with the result written";
  // Another encounter's checkpoint (a valid file whose identity differs): exit 6, no result.
  std::ofstream(t.d + "/ck.json")
      << R"({"format": "shearagg-encounter-checkpoint", "format_version": 1, "identity": {"event_index": 99}})";
  r = run_tool("dem-encounter", "--quiet --config run.json --snapshot s0.h5 --event e0.json --out c.h5 --checkpoint ck.json",
               t.d);
  EXPECT_EQ(r.code, 6) << r.err;
  EXPECT_NE(r.err.find("ck.json: identity."), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("belongs to another encounter"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(t.d + "/c.h5"));
  std::ofstream(t.d + "/ck.json") << "{not json";
  r = run_tool("dem-encounter", "--quiet --config run.json --snapshot s0.h5 --event e0.json --out c.h5 --checkpoint ck.json",
               t.d);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("ck.json: not valid JSON"), std::string::npos) << r.err;
  r = run_tool("dem-encounter", "--config run.json --snapshot s0.h5 --single --aggregate-id 0 --duration 1 --out d.h5 "
               "--checkpoint ck2.json", t.d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--checkpoint is for an event"), std::string::npos) << r.err;
}
