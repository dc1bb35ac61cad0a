// The real executables (mc-schedule, dem-encounter --model ballistic,
// population-update): a chain of events, determinism, conservation, and every kind
// of bad input with its own test (clear message naming the file and item, the
// documented non-zero exit code, no output file left behind).
#include <gtest/gtest.h>

#include <array>
#include <map>
#include <sstream>

#include <filesystem>
#include <fstream>

#include "contact/params.hpp"
#include "core/config.hpp"
#include "dem/resolve.hpp"
#include "io/h5.hpp"
#include "mc/monte_carlo.hpp"
#include "population/geometry.hpp"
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
      auto c =
          run_tool("population-update",
                   "--config run.json --snapshot " + s + " --event " + e + " --encounter " + r + " --out " + s1, dir);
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
      {"population-update",
       "--config run.json --snapshot s0.h5 --event e0.json --encounter r0.h5 --out s1.h5 "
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
    EXPECT_TRUE(r.err.find("is the input file") != std::string::npos ||
                r.err.find("are the same file") != std::string::npos)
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
  for (const std::string bad :
       {"--stride 0", "--stride -3", "--duration nan", "--duration inf", "--duration -1", "--duration 0"}) {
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
  expect_failure("population-update",
                 "--config run.json --snapshot text.h5 --event e0.json --encounter r0.h5 --out s1.h5", 3,
                 {"text.h5", "not an HDF5 file"}, "s1.h5");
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
  expect_failure("population-update",
                 "--config run.json --snapshot s0.h5 --event oe0.json --encounter r0.h5 --out s1.h5", 6,
                 {"oe0.json", "config_digest"}, "s1.h5");
  // A snapshot from another configuration is refused by every tool.
  expect_failure("mc-schedule", "--config run.json --snapshot o0.h5 --out x.json", 6, {"o0.h5", "configuration"},
                 "x.json");
  // Applying an encounter twice (the snapshot has moved on) is refused.
  ASSERT_EQ(run_tool("population-update",
                     "--config run.json --snapshot s0.h5 --event e0.json --encounter r0.h5 --out s1.h5", dir)
                .code,
            0);
  expect_failure("population-update",
                 "--config run.json --snapshot s1.h5 --event e0.json --encounter r0.h5 --out s2.h5", 6, {"event 0"},
                 "s2.h5");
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

TEST_F(BadInput, VersionLineNamesTheFormatsOfTheFilesWritten) {
  // The --version line goes into every progress record of the workflow; it must name the
  // format versions the tools actually write (it said 1 for formats at version 2).
  const std::int64_t pop = h5::open_file(dir + "/s0.h5").attr_int("format_version");
  const std::int64_t enc = h5::open_file(dir + "/r0.h5").attr_int("format_version");
  const auto ev = nlohmann::json::parse(std::ifstream(dir + "/e0.json"))["format_version"].get<std::int64_t>();
  for (const char* tool : {"mc-schedule", "dem-encounter", "population-update"}) {
    const auto v = run_tool(tool, "--version", dir);
    EXPECT_EQ(v.code, 0) << tool;
    for (const std::string& want : {"population " + std::to_string(pop) + ",", "encounter " + std::to_string(enc) + ",",
                                    "event " + std::to_string(ev) + ","})
      EXPECT_NE(v.out.find(want), std::string::npos) << tool << ": '" << want << "' not in " << v.out;
  }
}

// ------------------------------------------------------------ users' own aggregates
namespace {

// A dimer in the flow-gradient (y-z) plane at 45 degrees, touching within the rounding of
// the printed coordinates (gap -5e-9 a), and a monomer; ids 4 and 9; units of a.
const char* kDimerAndMonomer = "# dimer 4, monomer 9\n4 0 0 0\n4 0 1.41421356 1.41421356\n9 0 0 0\n";

struct UserDir {
  std::string dir;
  explicit UserDir(const std::string& name, const std::string& population = "B", int n0 = 3)
      : dir(shearagg::testing::scratch_dir(name)) {
    config = R"({"config_version": 1, "population": ")" + population + R"(", "seed": 3, "system": {"n0": )" +
             std::to_string(n0) + R"(}, "dem": {"model": "ballistic"}})";
    std::ofstream(dir + "/run.json") << config;
  }
  ~UserDir() { fs::remove_all(dir); }
  std::string p(const std::string& f) const { return dir + "/" + f; }
  void text(const std::string& name, const std::string& body) const { std::ofstream(p(name)) << body; }
  shearagg::testing::ToolRun init(const std::string& txt, const std::string& out = "s0.h5") const {
    return run_tool("population-update", "--init --config run.json --aggregates " + txt + " -o " + out, dir);
  }
  RunConfig cfg() const { return load_config(p("run.json")); }
  std::string config;
};

double pull_off_gap(const RunConfig& c) { return contact::make_model(contact::params_from_config(c), c.units()).h_po; }

}  // namespace

TEST(UsersOwnAggregates, TextDimerAndMonomerBecomeASnapshotLikeAnyOther) {
  UserDir u("user-dimer");
  u.text("my.txt", kDimerAndMonomer);
  const auto r = u.init("my.txt");
  ASSERT_EQ(r.code, 0) << r.err;
  const RunConfig c = u.cfg();
  const Population pop = read_population(u.p("s0.h5"));
  ASSERT_EQ(run_tool("population-update", "--init --config run.json -o monomers.h5", u.dir).code, 0);
  const Population monomers = read_population(u.p("monomers.h5"));  // --init for N0 = 3 monomers
  ASSERT_EQ(pop.aggregates.size(), 2u);
  EXPECT_EQ(pop.aggregates[0].id, 4);
  EXPECT_EQ(pop.aggregates[1].id, 9);
  EXPECT_EQ(pop.next_id, 10);
  EXPECT_EQ(pop.n0, 3);
  // Everything but the aggregates as for N0 monomers: scales, DeltaV, seed, digests.
  EXPECT_EQ(pop.delta_v, monomers.delta_v);
  EXPECT_EQ(pop.units.length, monomers.units.length);
  EXPECT_EQ(pop.seed, monomers.seed);
  EXPECT_EQ(pop.config_digest, c.digest);
  EXPECT_EQ(pop.next_event, 0);
  ASSERT_EQ(pop.history.size(), 1u);
  EXPECT_EQ(pop.history[0].outcome, "initial");
  EXPECT_EQ(pop.history[0].n_aggregates, 2);
  EXPECT_DOUBLE_EQ(pop.history[0].dimer_fraction, 0.5);
  for (const auto& a : pop.aggregates) {
    EXPECT_EQ(a.parent_a, -1);
    EXPECT_EQ(a.born_event, -1);
    EXPECT_EQ(a.clone_of, -1);
  }
  // The dimer: one bond by the contact rule (gap <= 0), centred, springs unstrained:
  // rods along the bond, opposite, no torsion (population B). Positions pass through
  // metres and back (one rounding each way): 1e-12 a.
  const Aggregate& d = pop.aggregates[0];
  ASSERT_EQ(d.size(), 2);
  EXPECT_LT(centre_of_mass(d).norm(), 1e-12);
  EXPECT_NEAR(d.x[1].y() - d.x[0].y(), 1.41421356, 1e-12);
  ASSERT_EQ(d.bonds.size(), 1u);
  const Bond& b = d.bonds[0];
  EXPECT_TRUE(b.has_springs);
  const Vec3 n = (d.x[1] - d.x[0]).normalized();
  EXPECT_LT((b.rod_p - n).norm(), 1e-12);
  EXPECT_LT((b.rod_q + n).norm(), 1e-12);
  EXPECT_EQ(b.torsion, 0.0);
  EXPECT_TRUE(pop.aggregates[1].bonds.empty());
  // A snapshot like any other: the Monte Carlo accepts it; the same input gives the same bytes.
  EXPECT_EQ(run_tool("mc-schedule", "--config run.json --snapshot s0.h5 -o e0.json", u.dir).code, 0);
  ASSERT_EQ(u.init("my.txt", "again.h5").code, 0);
  EXPECT_TRUE(same_bytes(u.p("s0.h5"), u.p("again.h5")));
  // Population A: the same bond without springs.
  UserDir a("user-dimer-A", "A");
  a.text("my.txt", kDimerAndMonomer);
  ASSERT_EQ(a.init("my.txt").code, 0);
  const Population pa = read_population(a.p("s0.h5"));
  ASSERT_EQ(pa.aggregates[0].bonds.size(), 1u);
  EXPECT_FALSE(pa.aggregates[0].bonds[0].has_springs);
}

TEST(UsersOwnAggregates, BondsFollowTheDemContactRuleWithItsHysteresis) {
  // A chain of three along x: pair (0,1) overlapping slightly (bonded: gap < 0), pair (1,2)
  // at half the pull-off gap. The contact switch forms a contact at gap <= 0 only, so
  // without a bond line particle 2 is not connected (error, its line named); listed, the
  // contact is kept (0 < gap <= h_po, docs/model.md 4.2). Listed beyond h_po: no contact.
  UserDir u("user-rule", "B", 3);
  const double h_po = pull_off_gap(u.cfg());
  ASSERT_GT(h_po, 1e-4) << "the test needs gaps that print distinctly";
  auto chain = [&](double gap12, const std::string& bonds) {
    std::ostringstream s;
    s.precision(17);
    s << "7 0 0 0\n7 1.999 0 0\n7 " << 1.999 + 2.0 + gap12 << " 0 0\n" << bonds;
    return s.str();
  };
  u.text("loose.txt", chain(0.5 * h_po, ""));
  auto r = u.init("loose.txt");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("loose.txt:3: aggregate 7"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not connected"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(u.p("s0.h5")));

  u.text("listed.txt", chain(0.5 * h_po, "bond 7 1 2\n"));
  r = u.init("listed.txt");
  ASSERT_EQ(r.code, 0) << r.err;
  const Population pop = read_population(u.p("s0.h5"));
  ASSERT_EQ(pop.aggregates[0].bonds.size(), 2u) << "(0,1) by gap <= 0 although not listed, (1,2) listed";
  EXPECT_EQ(pop.aggregates[0].bonds[0].p, 0);
  EXPECT_EQ(pop.aggregates[0].bonds[0].q, 1);
  EXPECT_EQ(pop.aggregates[0].bonds[1].p, 1);
  EXPECT_EQ(pop.aggregates[0].bonds[1].q, 2);

  u.text("far.txt", chain(2.0 * h_po, "bond 7 1 2\n"));
  r = u.init("far.txt", "s1.h5");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("far.txt: aggregate 7: the bond of the particles on lines 2 and 3 is no JKR contact"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(u.p("s1.h5")));
}

TEST(UsersOwnAggregates, BadAggregateFilesAreClearErrorsWithFileAndLine) {
  UserDir u("user-bad");
  struct Case {
    const char* name;
    std::string body;
    int code;
    std::vector<std::string> needles;
  };
  const Case cases[] = {
      // The DEM's overlap bound is gap -0.02 a (centre distance 1.98 a): 1.97 is beyond it ...
      {"overlap.txt", "1 0 0 0\n1 1.97 0 0\n2 0 0 0\n", 3, {"overlap.txt", "lines 1 and 2", "overlap"}},
      {"nan.txt", "1 0 0 0\n1 nan 0 0\n2 0 0 0\n", 3, {"nan.txt:2:", "non-finite"}},
      {"inf.txt", "1 0 0 0\n1 2 inf 0\n2 0 0 0\n", 3, {"inf.txt:2:", "non-finite"}},
      {"empty.txt", "", 3, {"empty.txt", "no particle lines"}},
      {"comments.txt", "# only a comment\n\n", 3, {"comments.txt", "no particle lines"}},
      {"fields.txt", "1 0 0 0\n1 2 0\n2 0 0 0\n", 3, {"fields.txt:2:", "fields"}},
      {"negative.txt", "1 0 0 0\n1 2 0 0\n-2 0 0 0\n", 3, {"negative.txt:3:", "aggregate id -2"}},
      {"twice.txt", "1 0 0 0\n1 2 0 0\n2 0 0 0\nbond 1 0 1\nbond 1 1 0\n", 3, {"twice.txt", "listed twice"}},
      // ... N0 is the file's particle count (4 here, 3 in the configuration), radius the configuration's.
      {"four.txt", "1 0 0 0\n1 2 0 0\n2 0 0 0\n3 0 0 0\n", 6, {"run.json", "system.n0 = 3", "four.txt", "4 primary"}},
      {"radius.txt", "radius 1e-6\n1 0 0 0\n1 2 0 0\n2 0 0 0\n", 6, {"radius.txt", "system.radius"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    u.text(c.name, c.body);
    const int before = shearagg::testing::count_files(u.dir);
    const auto r = u.init(c.name);
    EXPECT_EQ(r.code, c.code) << r.err;
    EXPECT_EQ(r.err.rfind("population-update: ", 0), 0u) << r.err;
    for (const auto& n : c.needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in " << r.err;
    EXPECT_FALSE(fs::exists(u.p("s0.h5")));
    EXPECT_EQ(shearagg::testing::count_files(u.dir), before);
  }
  // ... and 1.99 (gap -0.01 a) is inside it: accepted, and bonded (gap <= 0).
  u.text("inside.txt", "1 0 0 0\n1 1.99 0 0\n2 0 0 0\n");
  ASSERT_EQ(u.init("inside.txt").code, 0);
  EXPECT_EQ(read_population(u.p("s0.h5")).aggregates[0].bonds.size(), 1u);
  // --aggregates is for --init only.
  const auto r = run_tool("population-update", "--config run.json --aggregates inside.txt -o s9.h5", u.dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--init"), std::string::npos) << r.err;
}

// ------------------------------------------------------------ hand-made events
TEST(HandMadeEvent, ChosenPairAndOffsetRunThroughDemEncounterAndPopulationUpdate) {
  UserDir u("user-event");
  u.text("my.txt", kDimerAndMonomer);
  ASSERT_EQ(u.init("my.txt").code, 0);
  const RunConfig c = u.cfg();
  const double a = c.system.radius;
  // The monomer (9) 10 a upstream of the dimer (4), on the streamline y0 = 0.5 a: it hits
  // the dimer's upper particle (y = 0.71 a, |dy| < 2 a) ballistically.
  std::ostringstream off;
  off.precision(17);
  off << 0.0 << ' ' << 0.5 * a << ' ' << -10.0 * a;
  auto r = run_tool("mc-schedule",
                    "--config run.json --snapshot s0.h5 --pair 4 9 --offset " + off.str() + " -o e0.json", u.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(run_tool("mc-schedule", "--config run.json --snapshot s0.h5 --out drawn.json", u.dir).code, 0);
  const Event ev = read_event(u.p("e0.json")), drawn = read_event(u.p("drawn.json"));
  EXPECT_EQ(ev.id_i, 4);
  EXPECT_EQ(ev.id_j, 9);
  EXPECT_EQ(ev.size_i, 2);
  EXPECT_EQ(ev.size_j, 1);
  EXPECT_NEAR(ev.radius_i, 2.0, 1e-8);  // E1: 1 + half the centre distance 1.99999999
  EXPECT_DOUBLE_EQ(ev.radius_j, 1.0);
  EXPECT_DOUBLE_EQ(ev.eps, c.mc.eps_other);
  // Metres -> a -> metres in the file, a -> metres here: a few roundings, 1e-12 relative.
  EXPECT_NEAR(ev.offset.y(), 0.5, 1e-12);
  EXPECT_NEAR(ev.offset.z(), -10.0, 1e-11);
  // Everything else as drawn from the same stream.
  EXPECT_EQ(ev.event_index, drawn.event_index);
  EXPECT_EQ(ev.waiting_time, drawn.waiting_time);
  EXPECT_EQ(ev.f_tot, drawn.f_tot);
  EXPECT_EQ(ev.snapshot_digest, drawn.snapshot_digest);
  EXPECT_EQ(ev.config_digest, drawn.config_digest);
  // Run, re-run (identical bytes), apply.
  r = run_tool("dem-encounter", "--quiet --config run.json --snapshot s0.h5 --event e0.json -o r0.h5", u.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(
      run_tool("dem-encounter", "--quiet --config run.json --snapshot s0.h5 --event e0.json -o again.h5", u.dir).code,
      0);
  EXPECT_TRUE(same_bytes(u.p("r0.h5"), u.p("again.h5")));
  EXPECT_EQ(read_encounter(u.p("r0.h5")).outcome, "aggregation");
  r = run_tool("population-update", "--config run.json --snapshot s0.h5 --event e0.json --encounter r0.h5 -o s1.h5",
               u.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // One aggregate of 3 (id 10, from 4 and 9), then N_a = 1 < doubling_threshold N0: doubled.
  const Population s1 = read_population(u.p("s1.h5"));
  ASSERT_EQ(s1.aggregates.size(), 2u);
  EXPECT_EQ(s1.aggregates[0].size(), 3);
  EXPECT_EQ(s1.aggregates[0].parent_a, 4);
  EXPECT_EQ(s1.aggregates[0].parent_b, 9);
  EXPECT_EQ(s1.aggregates[0].id, 10);
  EXPECT_EQ(s1.aggregates[1].clone_of, 10);
  EXPECT_EQ(s1.doubling_events.size(), 1u);
  // The same event with the Stokesian model for a short time (0.5/gammadot: the monomer
  // moves 0.25 a, a miss), applied as well.
  r = run_tool("dem-encounter",
               "--quiet --config run.json --snapshot s0.h5 --event e0.json --model stokesian "
               "--duration 0.5 -o st.h5",
               u.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_encounter(u.p("st.h5")).outcome, "miss");
  r = run_tool("population-update", "--config run.json --snapshot s0.h5 --event e0.json --encounter st.h5 -o s1st.h5",
               u.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // A miss keeps both; N_a = 2 < doubling_threshold N0 (0.75 x 3 by default) doubles them.
  const size_t kept = 2 * (2.0 < c.mc.doubling_threshold * 3 ? 2 : 1);
  EXPECT_EQ(read_population(u.p("s1st.h5")).aggregates.size(), kept);
}

TEST(HandMadeEvent, BadPairOrOffsetIsAUsageError) {
  UserDir u("user-event-bad");
  u.text("my.txt", kDimerAndMonomer);
  ASSERT_EQ(u.init("my.txt").code, 0);
  const std::string base = "--config run.json --snapshot s0.h5 -o e.json ";
  struct Case {
    std::string args;
    std::vector<std::string> needles;
  };
  const Case cases[] = {
      {"--pair 4 4 --offset 0 1e-6 -1e-5", {"--pair", "twice"}},
      {"--pair 4 77 --offset 0 1e-6 -1e-5", {"--pair", "77", "s0.h5"}},
      {"--pair 4 9 --offset 0 nan -1e-5", {"--offset", "finite"}},
      {"--pair 4 9 --offset 0 1e-7 -1e-7", {"--offset", "R_i + R_j"}},  // 0.28 a < 3 a
      {"--pair 4 9", {"--offset"}},
      {"--offset 0 1e-6 -1e-5", {"--pair"}},
      {"--pair 4 --offset 0 1e-6 -1e-5", {"--pair"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = run_tool("mc-schedule", base + c.args, u.dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("mc-schedule: ", 0), 0u) << r.err;
    for (const auto& n : c.needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in " << r.err;
    EXPECT_FALSE(fs::exists(u.p("e.json")));
  }
}

// ------------------------------------------------------------ CLI conventions
TEST(CliConventions, OutputIsDashOOrDashDashOutInEveryToolWithOneOutput) {
  UserDir u("cli-out");
  u.text("my.txt", kDimerAndMonomer);
  std::ofstream(u.p("probe.json")) << R"({"positions": [[0,0,0],[3,0,0]]})";
  for (const std::string o : {"-o", "--out"}) {
    SCOPED_TRACE(o);
    const std::string s = "s" + o + ".h5", e = "e" + o + ".json", r = "r" + o + ".h5";
    ASSERT_EQ(run_tool("population-update", "--init --config run.json --aggregates my.txt " + o + " " + s, u.dir).code,
              0);
    ASSERT_EQ(run_tool("mc-schedule", "--config run.json --snapshot " + s + " " + o + " " + e, u.dir).code, 0);
    ASSERT_EQ(
        run_tool("dem-encounter", "--config run.json --snapshot " + s + " --event " + e + " " + o + " " + r, u.dir)
            .code,
        0);
    ASSERT_EQ(run_tool("population-update",
                       "--config run.json --snapshot " + s + " --event " + e + " --encounter " + r + " " + o + " n" + s,
                       u.dir)
                  .code,
              0);
    ASSERT_EQ(run_tool("stokes-probe", "probe.json " + o + " m" + o + ".json", u.dir).code, 0);
    EXPECT_TRUE(fs::exists(u.p("n" + s)));
    EXPECT_TRUE(fs::exists(u.p("m" + o + ".json")));
  }
  // The old spelling is refused, naming the new one (fit-fractal: tests/morphology).
  const auto r = run_tool("stokes-probe", "probe.json --output m.json", u.dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("-o/--out"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(u.p("m.json")));
}

TEST(CliConventions, DemEncounterRefusesOptionsItsModeDoesNotUse) {
  // --trajectory (and --integrator, --duration) used to be silently ignored with the
  // ballistic and merge models; now a usage error that says why. No output is written.
  UserDir u("cli-dem");
  u.text("my.txt", kDimerAndMonomer);
  ASSERT_EQ(u.init("my.txt").code, 0);
  ASSERT_EQ(run_tool("mc-schedule", "--config run.json --snapshot s0.h5 -o e0.json", u.dir).code, 0);
  const std::string base = "--config run.json --snapshot s0.h5 --event e0.json -o r.h5 ";
  struct Case {
    std::string args;
    std::vector<std::string> needles;
  };
  const Case cases[] = {
      {"--trajectory t.xyz", {"--trajectory", "stokesian", "ballistic", "no time steps"}},  // dem.model = ballistic
      {"--model merge --trajectory t.xdmf", {"--trajectory", "merge"}},
      {"--model ballistic --integrator explicit-paper", {"--integrator", "ballistic"}},
      {"--model ballistic --duration 3", {"--duration", "ballistic"}},
      {"--model stokesian --stride 5", {"--stride", "--trajectory"}},
      {"--aggregate-id 4", {"--aggregate-id", "--single"}},
      {"--aggregate 4", {"--aggregate", "--aggregate-id"}},  // renamed
      {"--single --aggregate-id 4 --duration 1 --model stokesian", {"--single", "--model"}},
      // Development integrators (DemSettings only) are not values of --integrator.
      {"--model stokesian --integrator rigid", {"--integrator", "\"rigid\" is in development", "\"implicit\""}},
      {"--model stokesian --integrator implicit-ros34pw2",
       {"--integrator", "\"implicit-ros34pw2\" is in development", "\"explicit-paper\""}},
      {"--model stokesian --integrator ros2", {"--integrator", "must be \"implicit\" or \"explicit-paper\""}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = run_tool("dem-encounter", base + c.args, u.dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("dem-encounter: ", 0), 0u) << r.err;
    for (const auto& n : c.needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in " << r.err;
    EXPECT_FALSE(fs::exists(u.p("r.h5")));
    EXPECT_FALSE(fs::exists(u.p("t.xyz")) || fs::exists(u.p("t.xdmf")) || fs::exists(u.p("t.h5")));
  }
  // With the stokesian model the trajectory is written (the option does what it says).
  const auto r =
      run_tool("dem-encounter", base + "--quiet --model stokesian --duration 0.2 --trajectory t.xyz --stride 5", u.dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(u.p("t.xyz")));
}

// One history-CSV writer: --export-history gives the bytes --history-csv wrote for the
// same snapshot, and takes nothing else.
TEST_F(BadInput, ExportHistoryWritesWhatHistoryCsvWrote) {
  ASSERT_EQ(run_tool("population-update",
                     "--config run.json --snapshot s0.h5 --event e0.json --encounter r0.h5 --out s1.h5 "
                     "--history-csv during.csv",
                     dir)
                .code,
            0);
  const auto r = run_tool("population-update", "--export-history --snapshot s1.h5 -o after.csv", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string during = shearagg::testing::slurp(dir + "/during.csv");
  EXPECT_EQ(shearagg::testing::slurp(dir + "/after.csv"), during);
  EXPECT_EQ(during.rfind("event_index,events_done,", 0), 0u);
  expect_failure("population-update", "--export-history --config run.json --snapshot s1.h5 -o x.csv", 2,
                 {"--export-history takes only --snapshot and -o"}, "x.csv");
  expect_failure("population-update", "--export-history -o x.csv", 2, {"needs --snapshot"}, "x.csv");
  expect_failure("population-update", "--init -o x.h5", 2, {"--config is required"}, "x.h5");
}
