// Reliability, one test per defect class: files that do not belong together are refused
// (exit 6), the snapshot digest covers geometry, failed writes leave nothing and exit
// 7, corrupted files are refused (exit 3) and never crash a tool, bad numbers and
// bounds get a named error, stokes-probe names file and key, root scale attributes
// carry units, encounter results are byte-identical for identical inputs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "core/config.hpp"
#include "dem/resolve.hpp"
#include "io/h5.hpp"
#include "mc/monte_carlo.hpp"
#include "population/snapshot_io.hpp"
#include "tool_runner.hpp"

using namespace shearagg;
using shearagg::testing::run_tool;
using shearagg::testing::slurp;
namespace fs = std::filesystem;

namespace {

const char* kConfig = R"({"config_version": 1, "population": "B", "seed": 3, "system": {"n0": 24},
                          "dem": {"model": "ballistic"}})";

std::string bytes_of(const std::string& f) {
  std::ifstream in(f, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void write_bytes(const std::string& f, const std::string& b) { std::ofstream(f, std::ios::binary) << b; }

// A scratch folder with a chain of ballistic events run by the real tools, kept at the
// first event whose result is an aggregation: s.h5 (the snapshot before it), e.json,
// r.h5 (an aggregation between two aggregates of several particles each when the chain
// reaches one, so that geometry matters).
class Reliability : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = shearagg::testing::scratch_dir(std::string("rel-") +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::ofstream(dir + "/run.json") << kConfig;
    ASSERT_EQ(run_tool("population-update", "--init --config run.json --out s.h5", dir).code, 0);
    for (int k = 0; k < 200; ++k) {
      ASSERT_EQ(run_tool("mc-schedule", "--config run.json --snapshot s.h5 --out e.json", dir).code, 0);
      auto d = run_tool("dem-encounter", "--config run.json --snapshot s.h5 --event e.json --out r.h5 --quiet", dir);
      ASSERT_EQ(d.code, 0) << d.err;
      const EncounterResult r = read_encounter(p("r.h5"));
      const Event ev = read_event(p("e.json"));
      if (r.outcome == "aggregation" && ev.size_i + ev.size_j >= 4) return;
      auto u = run_tool("population-update",
                        "--config run.json --snapshot s.h5 --event e.json --encounter r.h5 --out s1.h5", dir);
      ASSERT_EQ(u.code, 0) << u.err;
      fs::rename(p("s1.h5"), p("s.h5"));
    }
    FAIL() << "no aggregation of aggregates with >= 4 particles in 200 events";
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string p(const std::string& f) const { return dir + "/" + f; }

  // Runs `tool args`, expects `code`, the one-line format naming every needle, and no `out`.
  void expect_failure(const std::string& tool, const std::string& args, int code,
                      const std::vector<std::string>& needles, const std::string& out) {
    const int files_before = shearagg::testing::count_files(dir);
    auto r = run_tool(tool, args, dir);
    EXPECT_EQ(r.code, code) << tool << " " << args << ": " << r.err;
    EXPECT_EQ(r.err.rfind(tool + ": ", 0), 0u) << "one error format 'tool: message': " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    for (const auto& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not in: " << r.err;
    EXPECT_FALSE(fs::exists(p(out))) << out << " must not be written";
    EXPECT_EQ(shearagg::testing::count_files(dir), files_before) << "no temporary file may be left behind";
  }

  // Flips one byte (xor `mask`) at about `positions` evenly spaced offsets of `good`,
  // writes each copy to c.h5 and runs `tool args` (which read c.h5 and write `out`). Each
  // run must exit 0 with the bytes `ref` (after `normalize`, if given), or exit 3 naming
  // c.h5 and write nothing: never a crash, never another result. Counts both outcomes.
  struct FlipCounts {
    int accepted = 0, refused = 0;
  };
  FlipCounts flip_and_check(const std::string& good, size_t positions, char mask, const std::string& tool,
                            const std::string& args, const std::string& out, const std::string& ref,
                            const std::function<std::string(std::string)>& normalize = nullptr) {
    FlipCounts n;
    const size_t step = std::max<size_t>(1, good.size() / positions);
    for (size_t off = 0; off < good.size(); off += step) {
      std::string bad = good;
      bad[off] = static_cast<char>(bad[off] ^ mask);
      write_bytes(p("c.h5"), bad);
      auto r = run_tool(tool, args, dir);
      if (r.code == 0) {
        ++n.accepted;
        const std::string got = normalize ? normalize(bytes_of(p(out))) : bytes_of(p(out));
        EXPECT_EQ(got, ref) << tool << ", offset " << off << ": accepted with another output";
      } else {
        ++n.refused;
        EXPECT_EQ(r.code, 3) << tool << ", offset " << off << ": " << r.err;
        EXPECT_NE(r.err.find("c.h5"), std::string::npos) << tool << ", offset " << off << ": " << r.err;
        EXPECT_FALSE(fs::exists(p(out)));
      }
      fs::remove(p(out));
    }
    return n;
  }

  std::string dir;
};

const std::string kUpdate = "--config run.json --snapshot s.h5 --event e.json --encounter f.h5 --out n.h5";

}  // namespace

// ------------------------------------------------------------ 1. results that do not belong
TEST_F(Reliability, EncounterResultThatDoesNotBelongIsRefused) {
  // Each forgery is written by the project's own writer (a well-formed, internally
  // consistent file): only the checks that the result belongs can refuse it.
  const EncounterResult good = read_encounter(p("r.h5"));
  ASSERT_EQ(good.aggregates.size(), 1u);
  ASSERT_GE(good.aggregates[0].size(), 4);
  ASSERT_EQ(run_tool("population-update",
                     "--config run.json --snapshot s.h5 --event e.json --encounter r.h5 --out ok.h5", dir)
                .code,
            0)
      << "the genuine result is accepted";
  fs::remove(p("ok.h5"));
  struct Forgery {
    const char* item;  // the item the message must name
    std::function<void(EncounterResult&)> forge;
  };
  const Forgery forgeries[] = {
      {"@config_digest", [](EncounterResult& r) { r.config_digest = "0123456789abcdef"; }},
      {"@event_digest", [](EncounterResult& r) { r.event_digest = "0123456789abcdef"; }},
      {"@snapshot_digest", [](EncounterResult& r) { r.snapshot_digest = "0123456789abcdef"; }},
      {"@radius", [](EncounterResult& r) { r.units.length *= 1.01; }},
      {"@shear_rate", [](EncounterResult& r) { r.units.time *= 2; }},
      {"@viscosity", [](EncounterResult& r) { r.viscosity *= 3; }},
      {"@population", [](EncounterResult& r) { r.population = "A"; }},
      {"@event_index", [](EncounterResult& r) { r.event_index += 1; }},
      {"@outcome", [](EncounterResult& r) { r.outcome = "miss"; }},
      {"/aggregates/id", [](EncounterResult& r) { r.aggregates[0].id = 424242; }},
      // Conservation: one particle (with its bonds) dropped.
      {"/aggregates/particle_offset",
       [](EncounterResult& r) {
         Aggregate& a = r.aggregates[0];
         const int last = a.size() - 1;
         a.x.pop_back();
         std::vector<Bond> kept;
         for (const auto& b : a.bonds)
           if (b.q != last) kept.push_back(b);
         a.bonds = kept;
       }},
      // Overlap: particle 1 moved onto particle 0 (gap -2 a, far beyond the JKR bound).
      {"/aggregates/position", [](EncounterResult& r) { r.aggregates[0].x[1] = r.aggregates[0].x[0]; }},
      // A forged contact between the two particles farthest apart (more than 0.5 a apart:
      // checked below, so the forgery is really not a contact).
      {"/aggregates/bond_pairs",
       [](EncounterResult& r) {
         Aggregate& a = r.aggregates[0];
         Bond far;
         double best = -1;
         for (int i = 0; i < a.size(); ++i)
           for (int j = i + 1; j < a.size(); ++j) {
             const double g = (a.x[static_cast<size_t>(j)] - a.x[static_cast<size_t>(i)]).norm() - 2.0;
             if (g > best) {
               best = g;
               far.p = i;
               far.q = j;
             }
           }
         ASSERT_GT(best, 0.5);
         bool present = false;
         for (const auto& b : a.bonds) present = present || (b.p == far.p && b.q == far.q);
         ASSERT_FALSE(present);
         a.bonds.push_back(far);
       }},
      // The outcome "aggregation" with a contact graph that is not connected.
      {"/aggregates/bond_pairs", [](EncounterResult& r) { r.aggregates[0].bonds.clear(); }},
  };
  for (const auto& f : forgeries) {
    EncounterResult r = good;
    f.forge(r);
    write_encounter(p("f.h5"), r);
    SCOPED_TRACE(f.item);
    expect_failure("population-update", kUpdate, 6, {"f.h5", f.item}, "n.h5");
    fs::remove(p("f.h5"));
  }
}

TEST_F(Reliability, ResultOfAnotherConfigurationIsRefused) {
  // A result simulated with another shear rate (another configuration): refused by its
  // configuration digest, whatever else agrees.
  auto other = nlohmann::json::parse(kConfig);
  other["system"]["shear_rate"] = 20.0;
  std::ofstream(p("other.json")) << other.dump();
  const RunConfig c2 = load_config(p("other.json"));
  Population pop = read_population(p("s.h5"));
  pop.config_digest = c2.digest;
  write_population(p("s2.h5"), pop);
  ASSERT_EQ(run_tool("mc-schedule", "--config other.json --snapshot s2.h5 --out e2.json", dir).code, 0);
  ASSERT_EQ(run_tool("dem-encounter", "--config other.json --snapshot s2.h5 --event e2.json --out f.h5", dir).code, 0);
  expect_failure("population-update", kUpdate, 6, {"f.h5", "@config_digest"}, "n.h5");
}

// ------------------------------------------------------------ 2. the snapshot digest covers geometry
TEST_F(Reliability, EventFromASnapshotWithOtherGeometryIsRefused) {
  // s2.h5 has the same ids, sizes, time and counters as s.h5; only the shape of one
  // aggregate differs (a particle moved). An event drawn from it does not belong to s.h5.
  Population pop = read_population(p("s.h5"));
  Aggregate* big = nullptr;
  for (auto& a : pop.aggregates)
    if (a.size() >= 2 && !big) big = &a;
  ASSERT_NE(big, nullptr);
  big->x[0] += Vec3(0, 0, 1e-3);
  write_population(p("s2.h5"), pop);
  EXPECT_NE(population_digest(pop), population_digest(read_population(p("s.h5"))));
  ASSERT_EQ(run_tool("mc-schedule", "--config run.json --snapshot s2.h5 --out e2.json", dir).code, 0);
  expect_failure("dem-encounter", "--config run.json --snapshot s.h5 --event e2.json --out x.h5", 6,
                 {"e2.json", "snapshot_digest"}, "x.h5");
  ASSERT_EQ(run_tool("dem-encounter", "--config run.json --snapshot s2.h5 --event e2.json --out f.h5", dir).code, 0);
  expect_failure("population-update", "--config run.json --snapshot s.h5 --event e2.json --encounter f.h5 --out n.h5",
                 6, {"e2.json", "snapshot_digest"}, "n.h5");
}

// ------------------------------------------------------------ 3. failed writes
namespace {
// Runs a tool in a child process with RLIMIT_FSIZE = `limit` bytes; returns the wait status.
int run_with_file_limit(const std::string& tool, const std::vector<std::string>& args, const std::string& dir,
                        rlim_t limit, std::string* err) {
  const std::string err_path = dir + "/.limited.err";
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dir.c_str()) != 0) ::_exit(120);
    const int fd = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) ::_exit(121);
    ::dup2(fd, 2);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    rlimit rl{limit, limit};
    if (::setrlimit(RLIMIT_FSIZE, &rl) != 0) ::_exit(122);
    const std::string exe = std::string(SHEARAGG_TOOL_DIR) + "/" + tool;
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(exe.c_str()));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(123);
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  *err = slurp(err_path);
  fs::remove(err_path);
  return st;
}
}  // namespace

TEST_F(Reliability, FailedWriteLeavesNothingAndExits7) {
  // Under a file-size limit below the size of each output (512 bytes; snapshots and
  // results are > 10 kB, events ~1 kB) every write fails. Before the fix the tools
  // died of SIGXFSZ or segfaulted and left a truncated HDF5 file under the final name.
  ASSERT_GT(fs::file_size(p("s.h5")), 4096u);
  ASSERT_GT(fs::file_size(p("e.json")), 512u);
  struct Case {
    const char* tool;
    std::vector<std::string> args;
    const char* out;
  };
  const Case cases[] = {
      {"population-update", {"--init", "--config", "run.json", "--out", "o.h5"}, "o.h5"},
      {"population-update",
       {"--config", "run.json", "--snapshot", "s.h5", "--event", "e.json", "--encounter", "r.h5", "--out", "o.h5"},
       "o.h5"},
      {"dem-encounter",
       {"--config", "run.json", "--snapshot", "s.h5", "--event", "e.json", "--out", "o.h5", "--quiet"},
       "o.h5"},
      {"mc-schedule", {"--config", "run.json", "--snapshot", "s.h5", "--out", "o.json"}, "o.json"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.tool);
    const int files_before = shearagg::testing::count_files(dir);
    std::string err;
    const int st = run_with_file_limit(c.tool, c.args, dir, 512, &err);
    ASSERT_TRUE(WIFEXITED(st)) << "killed by signal " << (WIFSIGNALED(st) ? WTERMSIG(st) : 0) << ": " << err;
    EXPECT_EQ(WEXITSTATUS(st), 7) << err;
    EXPECT_EQ(err.rfind(std::string(c.tool) + ": ", 0), 0u) << err;
    EXPECT_NE(err.find(c.out), std::string::npos) << "the message names the file: " << err;
    EXPECT_FALSE(fs::exists(p(c.out)));
    EXPECT_EQ(shearagg::testing::count_files(dir), files_before) << "no temporary left";
  }
}

// ------------------------------------------------------------ 4. corrupted files
TEST_F(Reliability, ByteFlippedSnapshotIsRefusedOrHarmlessNeverACrash) {
  // Every byte position of the snapshot, in steps that cover the whole file (~300
  // positions): each flipped copy given to mc-schedule must exit 0 with the same event
  // as the intact file, or exit 3. Nothing else: no crash, no internal error, no other
  // event from a silently changed state.
  const std::string good = bytes_of(p("s.h5"));
  ASSERT_EQ(run_tool("mc-schedule", "--config run.json --snapshot s.h5 --out ref.json", dir).code, 0);
  const std::string ref = bytes_of(p("ref.json"));
  const FlipCounts n =
      flip_and_check(good, 300, 0x5a, "mc-schedule", "--config run.json --snapshot c.h5 --out c.json", "c.json", ref);
  EXPECT_GT(n.refused, 0);
  RecordProperty("accepted", n.accepted);
  RecordProperty("refused", n.refused);
}

TEST_F(Reliability, ByteFlippedSnapshotGivenToAnalyzeMorphologyIsRefusedOrHarmless) {
  // analyze-morphology sniffs the file kind from a string attribute before it reads the
  // snapshot: that read is guarded too. ~150 positions: the same table as the intact
  // file's, or exit 3 naming the file; never a crash.
  const std::string good = bytes_of(p("s.h5"));
  ASSERT_EQ(run_tool("analyze-morphology", "s.h5 --csv ref.csv", dir).code, 0);
  const std::string ref = bytes_of(p("ref.csv"));
  // The table names its input: compared with the intact file's under that name.
  const auto as_s = [](std::string t) {
    for (size_t k; (k = t.find("c.h5")) != std::string::npos;) t.replace(k, 4, "s.h5");
    return t;
  };
  EXPECT_GT(flip_and_check(good, 150, 0x5a, "analyze-morphology", "c.h5 --csv c.csv", "c.csv", ref, as_s).refused, 0);
}

TEST_F(Reliability, ByteFlippedEncounterResultIsRefusedOrHarmlessNeverACrash) {
  // The same for the encounter result given to population-update (~150 positions): the
  // next snapshot is the intact one's, or the run exits 3.
  const std::string good = bytes_of(p("r.h5"));
  const std::string args = "--config run.json --snapshot s.h5 --event e.json --encounter c.h5 --out c1.h5";
  fs::copy_file(p("r.h5"), p("c.h5"));
  ASSERT_EQ(run_tool("population-update", args, dir).code, 0);
  const std::string ref = bytes_of(p("c1.h5"));
  fs::remove(p("c1.h5"));
  EXPECT_GT(flip_and_check(good, 150, static_cast<char>(0xa5), "population-update", args, "c1.h5", ref).refused, 0);
}

TEST_F(Reliability, CorruptedDataspaceOrAttributeIsAnInputError) {
  // A dataset whose declared extent is far beyond the file (a corrupted dataspace used
  // to make mc-schedule allocate tens of GB), and attributes with a non-scalar
  // dataspace: exit 3 naming the item, no allocation beyond the file.
  fs::copy_file(p("s.h5"), p("c.h5"));
  {
    hid_t f = H5Fopen(p("c.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "/history/time", H5P_DEFAULT), 0);
    const hsize_t huge = hsize_t{1} << 40, chunk = 1024;
    hid_t sp = H5Screate_simple(1, &huge, nullptr);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, &chunk);  // chunked: nothing is allocated in the file
    hid_t ds = H5Dcreate2(f, "/history/time", H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    H5Dclose(ds);
    H5Pclose(dcpl);
    H5Sclose(sp);
    H5Fclose(f);
  }
  expect_failure("mc-schedule", "--config run.json --snapshot c.h5 --out x.json", 3, {"c.h5", "/history/time"},
                 "x.json");
  fs::remove(p("c.h5"));
  fs::copy_file(p("s.h5"), p("c.h5"));
  {
    hid_t f = H5Fopen(p("c.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Adelete(f, "next_event"), 0);
    const hsize_t n = 1000;
    hid_t sp = H5Screate_simple(1, &n, nullptr);
    hid_t a = H5Acreate2(f, "next_event", H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<std::int64_t> v(n, 0);
    H5Awrite(a, H5T_NATIVE_INT64, v.data());
    H5Aclose(a);
    H5Sclose(sp);
    H5Fclose(f);
  }
  expect_failure("mc-schedule", "--config run.json --snapshot c.h5 --out x.json", 3, {"c.h5", "next_event"}, "x.json");
}

// ------------------------------------------------------------ 5. bad numbers and bounds
TEST_F(Reliability, BadNumbersAndUnboundedWorkGetANamedError) {
  const std::string sched = "--config %c --snapshot s.h5 --out x.json";
  auto with = [&](const std::string& cfg_text) {
    std::ofstream(p("bad.json")) << cfg_text;
    return "--config bad.json --snapshot s.h5 --out x.json";
  };
  // Config: out of double range, float-to-integer overflow, above the n0 cap, duplicate key.
  expect_failure("mc-schedule", with(R"({"config_version": 1, "system": {"radius": 1e400}})"), 4,
                 {"bad.json", "system.radius"}, "x.json");
  expect_failure("mc-schedule", with(R"({"config_version": 1, "system": {"n0": 1e30}})"), 4, {"bad.json", "system.n0"},
                 "x.json");
  expect_failure("mc-schedule", with(R"({"config_version": 1, "system": {"n0": 20000}})"), 4,
                 {"bad.json", "system.n0", "10000"}, "x.json");
  expect_failure("mc-schedule", with(R"({"config_version": 1, "seed": 1, "seed": 2})"), 4,
                 {"bad.json", "seed", "duplicate"}, "x.json");
  expect_failure("mc-schedule", with(R"({"config_version": 1, "system": {"n0": 20, "n0": 30}})"), 4,
                 {"bad.json", "system.n0", "duplicate"}, "x.json");
  // Event: out of range number, duplicate key, absurd size.
  const std::string ev = bytes_of(p("e.json"));
  auto event_with = [&](const std::string& from, const std::string& to) {
    std::string t = ev;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    write_bytes(p("be.json"), t);
    return "--config run.json --snapshot s.h5 --event be.json --out x.h5";
  };
  expect_failure("dem-encounter", event_with("\"eps\":", "\"eps\": 1e400, \"eps_\":"), 3, {"be.json", "eps"}, "x.h5");
  expect_failure("dem-encounter", event_with("\"eps\":", "\"kernel\": \"encounter\", \"eps\":"), 3,
                 {"be.json", "kernel", "duplicate"}, "x.h5");
  expect_failure("dem-encounter", event_with("\"sizes\": [", "\"sizes\": [1e30, "), 3, {"be.json", "sizes"}, "x.h5");
  // Snapshot with n0 = 0.
  Population pop = read_population(p("s.h5"));
  pop.n0 = 0;
  write_population(p("z.h5"), pop);
  expect_failure("mc-schedule", "--config run.json --snapshot z.h5 --out x.json", 3, {"z.h5", "@n0"}, "x.json");
  // Unbounded work: --duration beyond the named limit is a usage error.
  expect_failure("dem-encounter",
                 "--config run.json --snapshot s.h5 --event e.json --out x.h5 --model stokesian "
                 "--duration 1e9",
                 2, {"--duration", "limit"}, "x.h5");
}

TEST(ReliabilityLib, EncounterDurationOnTheStagnationStreamlineIsCapped) {
  // E20 is (|z0| - R_ij)/|y0| + 4 pi n_rot: an offset with y0 = 0 (a valid E7 draw) gave
  // ~5e13/gammadot. It is capped at the named limit (and at most the limit otherwise).
  Event ev;
  ev.offset = Vec3(0.3, 0.0, -8.0);
  ev.radius_i = ev.radius_j = 1.0;
  bool capped = false;
  EXPECT_EQ(dem::capped_encounter_duration(ev, 1.0, &capped), dem::kMaxEncounterDuration);
  EXPECT_TRUE(capped);
  ev.offset = Vec3(0.3, 1.0, -8.0);  // an ordinary offset: E20 unchanged, 6 + 4 pi
  EXPECT_DOUBLE_EQ(dem::capped_encounter_duration(ev, 1.0, &capped), 6.0 + 4.0 * M_PI);
  EXPECT_FALSE(capped);
}

// ------------------------------------------------------------ 6. stokes-probe
TEST_F(Reliability, StokesProbeNamesFileAndKeyWithItsDocumentedCodes) {
  struct Case {
    const char* json;
    std::vector<std::string> needles;
  };
  const Case cases[] = {
      {R"({"positions": [[0,0,0],[3,0,0]], "forcse": [[1,0,0],[0,0,0]]})", {"forcse", "unknown"}},
      {R"({"positions": [[0,0,0]], "params": {"radiuss": 1}})", {"params.radiuss"}},
      {R"({"positions": [[0,0,0]], "params": {"lubrication_cutoff": -1}})", {"params"}},
      {R"({"positions": [[0,0,0]], "shear_rate": 1e400})", {"shear_rate"}},
      {R"({"positions": [[0,0,0]], "positions": [[1,0,0]]})", {"positions", "duplicate"}},
      {R"({"positions": [[0,0,0],[3,0,0]], "groups": [[0, 7]]})", {"groups[0]"}},
      {R"({"positions": [[0,0,"x"]]})", {"positions[0]"}},
  };
  for (const auto& c : cases) {
    write_bytes(p("probe.json"), c.json);
    auto needles = c.needles;
    needles.push_back("probe.json");
    SCOPED_TRACE(c.json);
    expect_failure("stokes-probe", "probe.json -o out.json", 3, needles, "out.json");
  }
}

// ------------------------------------------------------------ 7. units of the root scale attributes
TEST_F(Reliability, RootScaleAttributesCarryUnits) {
  for (const char* f : {"s.h5", "r.h5"}) {
    hid_t file = H5Fopen(p(f).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    for (const auto& [name, unit] : std::vector<std::pair<std::string, std::string>>{
             {"radius_unit", "m"}, {"shear_rate_unit", "1/s"}, {"viscosity_unit", "Pa s"}}) {
      SCOPED_TRACE(std::string(f) + " " + name);
      ASSERT_GT(H5Aexists(file, name.c_str()), 0);
      hid_t a = H5Aopen(file, name.c_str(), H5P_DEFAULT);
      hid_t t = H5Aget_type(a);
      EXPECT_GT(H5Tis_variable_str(t), 0) << "variable-length, so h5py reads str";
      EXPECT_EQ(H5Tget_cset(t), H5T_CSET_UTF8);
      H5Tclose(t);
      H5Aclose(a);
      const h5::Group root = h5::open_file(p(f));
      EXPECT_EQ(root.attr_string(name), unit);
    }
    H5Fclose(file);
  }
}

// ------------------------------------------------------------ 8. byte-identical encounter results
TEST_F(Reliability, EncounterResultsAreByteIdenticalForIdenticalInputs) {
  // The Stokesian model measures its wall time; it used to be written into the result
  // (diagnostics.wall_seconds), so two runs differed. A short stokesian encounter twice.
  const std::string args = "--config run.json --snapshot s.h5 --event e.json --model stokesian --duration 0.5 --out ";
  ASSERT_EQ(run_tool("dem-encounter", args + "a.h5", dir).code, 0);
  ASSERT_EQ(run_tool("dem-encounter", args + "b.h5", dir).code, 0);
  EXPECT_EQ(bytes_of(p("a.h5")), bytes_of(p("b.h5")));
  EXPECT_FALSE(read_encounter(p("a.h5")).diagnostics.contains("wall_seconds"));
}
