// The real executables (mc-schedule, dem-encounter --model ballistic,
// population-update): a chain of events, determinism, conservation, and every kind
// of bad input with its own test (clear message naming the file and item, the
// documented non-zero exit code, no output file left behind).
#include <gtest/gtest.h>

#include <array>
#include <map>

#include <filesystem>
#include <fstream>

#include "core/config.hpp"
#include "dem/resolve.hpp"
#include "io/h5.hpp"
#include "mc/monte_carlo.hpp"
#include "population/snapshot_io.hpp"
#include "tool_runner.hpp"

using namespace shearagg;
using shearagg::testing::run_tool;
namespace fs = std::filesystem;

namespace {

const char* kConfig = R"({"config_version": 1, "population": "B", "seed": 3, "system": {"n0": 24},
                          "dem": {"model": "ballistic"}})";

struct Chain {
  std::string dir;
  explicit Chain(const std::string& name) : dir(shearagg::testing::scratch_dir(name)) {
    std::ofstream(dir + "/run.json") << kConfig;
  }
  ~Chain() { fs::remove_all(dir); }
  std::string p(const std::string& f) const { return dir + "/" + f; }
  void run_events(int n) {
    ASSERT_EQ(run_tool("population-update", "--init --config run.json --out s0.h5", dir).code, 0);
    for (int k = 0; k < n; ++k) {
      const std::string s = "s" + std::to_string(k) + ".h5", e = "e" + std::to_string(k) + ".json",
                        r = "r" + std::to_string(k) + ".h5", s1 = "s" + std::to_string(k + 1) + ".h5";
      auto a = run_tool("mc-schedule", "--config run.json --snapshot " + s + " --out " + e, dir);
      ASSERT_EQ(a.code, 0) << a.err;
      auto b = run_tool("dem-encounter", "--config run.json --snapshot " + s + " --event " + e + " --out " + r, dir);
      ASSERT_EQ(b.code, 0) << b.err;
      auto c = run_tool("population-update",
                        "--config run.json --snapshot " + s + " --event " + e + " --encounter " + r + " --out " + s1,
                        dir);
      ASSERT_EQ(c.code, 0) << c.err;
    }
  }
};

bool same_bytes(const std::string& a, const std::string& b) {
  return shearagg::testing::slurp(a) == shearagg::testing::slurp(b) && !shearagg::testing::slurp(a).empty();
}

}  // namespace

TEST(Tools, ChainIsDeterministicAndConservesParticles) {
  Chain a("chain-a"), b("chain-b");
  a.run_events(12);
  b.run_events(12);
  for (int k = 0; k <= 12; ++k) {
    const std::string s = "s" + std::to_string(k) + ".h5";
    EXPECT_TRUE(same_bytes(a.p(s), b.p(s))) << s << " differs between identical runs";
    const Population pop = read_population(a.p(s));
    const std::int64_t expected = 24 * (std::int64_t{1} << pop.doubling_events.size());
    EXPECT_EQ(pop.total_particles(), expected) << s;
    EXPECT_EQ(pop.next_event, k);
    EXPECT_EQ(static_cast<int>(pop.history.size()), k + 1);  // initial row + one per event
  }
  for (int k = 0; k < 12; ++k) {
    const std::string e = "e" + std::to_string(k) + ".json";
    EXPECT_TRUE(same_bytes(a.p(e), b.p(e))) << e;
  }
}

TEST(Tools, AggregatesThatKeepTheirIdKeepTheirLineage) {
  // Regression: a missed encounter used to reset parent_a, parent_b, born_event and
  // clone_of of both aggregates to -1 (population A, seed 5, N0 = 20, ballistic: event
  // 12 misses). Every aggregate present before and after an event keeps its lineage,
  // over doublings (clones) and misses.
  nlohmann::json d = nlohmann::json::parse(kConfig);
  d["population"] = "A";
  d["seed"] = 5;
  d["system"]["n0"] = 20;
  const RunConfig c = parse_config(d, "test");
  Population pop = mc::initial_population(c);
  int misses = 0, checked = 0;
  for (int k = 0; k < 200 && pop.aggregates.size() > 1; ++k) {
    std::map<std::int64_t, std::array<std::int64_t, 4>> before;
    for (const auto& a : pop.aggregates) before[a.id] = {a.parent_a, a.parent_b, a.born_event, a.clone_of};
    const Event ev = mc::schedule_event(pop, c);
    const EncounterResult r = dem::resolve_encounter(pop, ev, c, {});
    misses += r.outcome == "miss" ? 1 : 0;
    mc::apply_encounter(pop, ev, r, c);
    for (const auto& a : pop.aggregates) {
      const auto it = before.find(a.id);
      if (it == before.end()) continue;
      ++checked;
      const std::array<std::int64_t, 4> now = {a.parent_a, a.parent_b, a.born_event, a.clone_of};
      EXPECT_EQ(now, it->second) << "aggregate " << a.id << " after event " << k << " (" << r.outcome << ")";
    }
  }
  EXPECT_GT(misses, 0) << "the chain must contain misses to test what it names";
  EXPECT_GT(checked, 0);
}

TEST(Tools, LongBallisticRunConservesPrimaryParticles) {
  // In-process (same library calls as the tools) for speed: 1500 events, N0 = 60,
  // population B (bonds with spring state), through several doublings.
  nlohmann::json d = nlohmann::json::parse(kConfig);
  d["system"]["n0"] = 60;
  const RunConfig c = parse_config(d, "test");
  Population pop = mc::initial_population(c);
  for (int k = 0; k < 1500; ++k) {
    const Event ev = mc::schedule_event(pop, c);
    const EncounterResult r = dem::resolve_encounter(pop, ev, c, {});
    mc::apply_encounter(pop, ev, r, c);
    ASSERT_EQ(pop.total_particles(), 60 * (std::int64_t{1} << pop.doubling_events.size())) << "event " << k;
    ASSERT_GE(static_cast<double>(pop.aggregates.size()), 0.75 * 60) << "doubling keeps N_a >= 3 N0 / 4";
  }
  EXPECT_GT(pop.doubling_events.size(), 2u);
}

// ------------------------------------------------------------------ bad input
class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = shearagg::testing::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::ofstream(dir + "/run.json") << kConfig;
    ASSERT_EQ(run_tool("population-update", "--init --config run.json --out s0.h5", dir).code, 0);
    ASSERT_EQ(run_tool("mc-schedule", "--config run.json --snapshot s0.h5 --out e0.json", dir).code, 0);
    ASSERT_EQ(run_tool("dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json --out r0.h5", dir).code, 0);
  }
  void TearDown() override { fs::remove_all(dir); }
  // Runs and checks: exit code, message contains each needle, `out` not created.
  void expect_failure(const std::string& tool, const std::string& args, int code,
                      const std::vector<std::string>& needles, const std::string& out) {
    const int files_before = shearagg::testing::count_files(dir);
    auto r = run_tool(tool, args, dir);
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_EQ(r.err.rfind(tool + ": ", 0), 0u) << "one error format 'tool: message': " << r.err;
    for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in: " << r.err;
    EXPECT_FALSE(fs::exists(dir + "/" + out)) << out << " must not be written";
    EXPECT_EQ(shearagg::testing::count_files(dir), files_before) << "no temporary file may be left behind";
  }
  std::string dir;
};

TEST_F(BadInput, OutputThatIsAnInputIsRefusedAndTheInputKept) {
  // Regression: an output path naming an input overwrote it. Every tool refuses it
  // (exit 2, both paths named), also through another spelling of the same path, and
  // the input is byte-identical afterwards.
  const auto bytes = [&](const std::string& f) {
    std::ifstream in(dir + "/" + f, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string s0 = bytes("s0.h5"), e0 = bytes("e0.json"), r0 = bytes("r0.h5");
  struct Case {
    const char* tool;
    std::string args;
  };
  const Case cases[] = {
      {"mc-schedule", "--config run.json --snapshot s0.h5 --out ./s0.h5"},
      {"mc-schedule", "--config run.json --snapshot s0.h5 --out run.json"},
      {"population-update", "--config run.json --snapshot s0.h5 --event e0.json --encounter r0.h5 --out r0.h5"},
      {"population-update", "--config run.json --snapshot s0.h5 --event e0.json --encounter r0.h5 --out s1.h5 "
                            "--history-csv e0.json"},
      {"dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json --out e0.json"},
      {"dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json --out r9.h5 --trajectory ../" +
                            fs::path(dir).filename().string() + "/s0.h5"},
      {"dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json --out r9.h5 --trajectory r9.h5"},
      {"stokes-probe", "run.json -o run.json"},
      {"analyze-morphology", "s0.h5 --csv s0.h5"},
      {"fit-fractal", "s0.h5 -o s0.h5"},
  };
  for (const auto& c : cases) {
    const auto r = run_tool(c.tool, c.args, dir);
    EXPECT_EQ(r.code, 2) << c.tool << " " << c.args << ": " << r.err;
    EXPECT_TRUE(r.err.find("is the input file") != std::string::npos || r.err.find("are the same file") != std::string::npos)
        << r.err;
    EXPECT_EQ(r.err.rfind(std::string(c.tool) + ": ", 0), 0u) << r.err;
  }
  EXPECT_EQ(bytes("s0.h5"), s0);
  EXPECT_EQ(bytes("e0.json"), e0);
  EXPECT_EQ(bytes("r0.h5"), r0);
  EXPECT_FALSE(fs::exists(dir + "/r9.h5"));
}

TEST_F(BadInput, DemEncounterRefusesAStrideOrDurationItWouldReplace) {
  // Regression: --stride <= 0 silently became 1, --duration nan silently meant E20,
  // --duration inf ran forever. Each is a usage error naming the option; no output.
  const std::string base = "--config run.json --snapshot s0.h5 --event e0.json --out r1.h5 --trajectory t1.xyz ";
  for (const std::string bad : {"--stride 0", "--stride -3", "--duration nan", "--duration inf", "--duration -1",
                                "--duration 0"}) {
    expect_failure("dem-encounter", base + bad, 2, {bad.substr(0, bad.find(' '))}, "r1.h5");
    EXPECT_FALSE(fs::exists(dir + "/t1.xyz")) << bad;
  }
}

TEST_F(BadInput, MissingFile) {
  expect_failure("mc-schedule", "--config run.json --snapshot nope.h5 --out e.json", 3, {"nope.h5", "no such file"},
                 "e.json");
  expect_failure("mc-schedule", "--config none.json --snapshot s0.h5 --out e.json", 3, {"none.json"}, "e.json");
}

TEST_F(BadInput, TruncatedHdf5File) {
  const std::string full = shearagg::testing::slurp(dir + "/s0.h5");
  std::ofstream(dir + "/cut.h5", std::ios::binary) << full.substr(0, full.size() / 2);
  expect_failure("mc-schedule", "--config run.json --snapshot cut.h5 --out e.json", 3, {"cut.h5"}, "e.json");
}

TEST_F(BadInput, NotAnHdf5File) {
  std::ofstream(dir + "/text.h5") << "this is not HDF5\n";
  expect_failure("population-update", "--config run.json --snapshot text.h5 --event e0.json --encounter r0.h5 --out s1.h5",
                 3, {"text.h5", "not an HDF5 file"}, "s1.h5");
}

TEST_F(BadInput, WrongFormatVersion) {
  {
    h5::Group f = h5::create_file(dir + "/v99.h5");
    f.set_attr("format", "shearagg-population");
    f.set_attr("format_version", std::int64_t{99});
    f.close_file();
  }
  expect_failure("mc-schedule", "--config run.json --snapshot v99.h5 --out e.json", 3,
                 {"v99.h5", "format_version", "unsupported version 99"}, "e.json");
  // An encounter file given where a snapshot is expected.
  expect_failure("mc-schedule", "--config run.json --snapshot r0.h5 --out e.json", 3,
                 {"r0.h5", "@format", "shearagg-population"}, "e.json");
}

TEST_F(BadInput, MissingDatasetIsNamed) {
  {
    h5::Group f = h5::create_file(dir + "/hollow.h5");
    f.set_attr("format", "shearagg-population");
    f.set_attr("format_version", std::int64_t{2});
    f.close_file();
  }
  expect_failure("mc-schedule", "--config run.json --snapshot hollow.h5 --out e.json", 3, {"hollow.h5", "@radius"},
                 "e.json");
}

TEST_F(BadInput, UnknownOrMisspelledConfigKey) {
  std::ofstream(dir + "/typo.json") << R"({"config_version": 1, "system": {"shear_rtae": 10}})";
  expect_failure("population-update", "--init --config typo.json --out s.h5", 4, {"typo.json", "system.shear_rtae"},
                 "s.h5");
  std::ofstream(dir + "/broken.json") << R"({"config_version": 1, )";
  expect_failure("population-update", "--init --config broken.json --out s.h5", 4, {"broken.json", "not valid JSON"},
                 "s.h5");
}

TEST_F(BadInput, NonPhysicalConfigValues) {
  std::ofstream(dir + "/neg.json") << R"({"config_version": 1, "system": {"radius": -5e-7}})";
  expect_failure("population-update", "--init --config neg.json --out s.h5", 4, {"neg.json", "system.radius"}, "s.h5");
  std::ofstream(dir + "/phi.json") << R"({"config_version": 1, "system": {"volume_fraction": 1.5}})";
  expect_failure("population-update", "--init --config phi.json --out s.h5", 4, {"system.volume_fraction"}, "s.h5");
}

TEST_F(BadInput, EncounterThatDoesNotMatchTheEvent) {
  // Draw event 0 from another seed: different pair; the encounter r0.h5 belongs to e0.json.
  std::string other = kConfig;
  other.replace(other.find("\"seed\": 3"), 9, "\"seed\": 4");
  std::ofstream(dir + "/other.json") << other;
  ASSERT_EQ(run_tool("population-update", "--init --config other.json --out o0.h5", dir).code, 0);
  ASSERT_EQ(run_tool("mc-schedule", "--config other.json --snapshot o0.h5 --out oe0.json", dir).code, 0);
  // The other event with this run's snapshot and encounter: refused (exit 6, mismatch).
  expect_failure("population-update", "--config run.json --snapshot s0.h5 --event oe0.json --encounter r0.h5 --out s1.h5",
                 6, {"oe0.json", "config_digest"}, "s1.h5");
  // A snapshot from another configuration is refused by every tool.
  expect_failure("mc-schedule", "--config run.json --snapshot o0.h5 --out x.json", 6, {"o0.h5", "configuration"},
                 "x.json");
  // Applying an encounter twice (the snapshot has moved on) is refused.
  ASSERT_EQ(run_tool("population-update", "--config run.json --snapshot s0.h5 --event e0.json --encounter r0.h5 --out s1.h5", dir).code, 0);
  expect_failure("population-update", "--config run.json --snapshot s1.h5 --event e0.json --encounter r0.h5 --out s2.h5",
                 6, {"event 0"}, "s2.h5");
}

TEST_F(BadInput, MalformedEventJson) {
  std::ofstream(dir + "/bad.json") << R"({"format": "shearagg-event", "format_version": 1, "event_index": 0})";
  expect_failure("dem-encounter", "--config run.json --snapshot s0.h5 --event bad.json --out r.h5", 3,
                 {"bad.json", "field"}, "r.h5");
}

TEST_F(BadInput, UsageErrorsAndHelp) {
  auto r = run_tool("mc-schedule", "--snapshot s0.h5", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--config"), std::string::npos);
  auto h = run_tool("dem-encounter", "--help", dir);
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--model"), std::string::npos);
  auto v = run_tool("population-update", "--version", dir);
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("shearagg"), std::string::npos);
}
