// The real executables analyze-morphology and fit-fractal (from SHEARAGG_TOOL_DIR): bad input
// gives "tool: message" on stderr, the documented exit code, and no output file (nor a
// temporary) left behind; good input gives deterministic outputs; HDF5 snapshots are read.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/rng.hpp"
#include "morphology/geometries.hpp"
#include "morphology/text_import.hpp"
#include "population/snapshot_io.hpp"
#include "tool_runner.hpp"

namespace fs = std::filesystem;
namespace tg = shearagg::morphology::testgeo;

namespace {

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("shearagg_morph_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& f) const { return (path_ / f).string(); }
  std::string path() const { return path_.string(); }
  std::set<std::string> files() const {
    std::set<std::string> s;
    for (const auto& e : fs::directory_iterator(path_)) s.insert(e.path().filename().string());
    return s;
  }

 private:
  fs::path path_;
};

void write(const std::string& path, const std::string& text) {
  std::ofstream o(path, std::ios::binary);
  o << text;
}

using shearagg::testing::slurp;
using shearagg::testing::ToolRun;

// Runs "tool args" in the test's folder (tests/tool_runner.hpp: exit code, stdout, stderr).
ToolRun run(const std::string& tool, const std::string& args, const TempDir& d) {
  return shearagg::testing::run_tool(tool, args, d.path());
}

}  // namespace

TEST(MorphologyTools, AnalyzeBadInputFailsCleanly) {
  struct Case {
    std::string name, text, extra;
    int code;
  };
  const std::vector<Case> cases = {
      {"empty file", "", "", 3},
      {"comments only", "# nothing\n", "", 3},
      {"nan", "1 0 0 0\n1 2 nan 0\n", "", 3},
      {"overlap", "1 0 0 0\n1 1.2 0 0\n", "", 3},
      {"malformed", "1 0 0 0\n1 2 0\n", "", 3},
      {"not a number", "1 0 0 0\n1 2 0 O\n", "", 3},
      {"metres without radius", "1 0 0 0\n", "--units m", 3},
      {"unit mismatch", "units m\nradius 5e-7\n1 0 0 0\n", "--units a", 6},
      {"bad option value", "1 0 0 0\n", "--bond-tol -1", 2},
      {"unknown option", "1 0 0 0\n", "--frobnicate", 2},
      {"bad format", "1 0 0 0\n", "--format xyz", 2},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir d;
    write(d / "in.txt", c.text);
    const ToolRun r = run("analyze-morphology",
                          "'" + (d / "in.txt") + "' --csv '" + (d / "a.csv") + "' --json '" + (d / "a.json") +
                              "' --stats '" + (d / "s.json") + "' " + c.extra,
                          d);
    EXPECT_EQ(r.code, c.code);
    EXPECT_EQ(r.err.rfind("analyze-morphology: ", 0), 0u) << r.err;
    EXPECT_EQ(d.files(), (std::set<std::string>{"in.txt"}));  // no output, no temporary
  }
  {
    TempDir d;  // missing input file
    EXPECT_EQ(run("analyze-morphology", "'" + (d / "none.txt") + "' --csv '" + (d / "a.csv") + "'", d).code, 3);
    EXPECT_EQ(d.files(), (std::set<std::string>{}));
  }
  {
    TempDir d;  // no output requested
    write(d / "in.txt", "1 0 0 0\n");
    EXPECT_EQ(run("analyze-morphology", "'" + (d / "in.txt") + "'", d).code, 2);
  }
  {
    TempDir d;  // output folder missing -> Io
    write(d / "in.txt", "1 0 0 0\n");
    EXPECT_EQ(run("analyze-morphology", "'" + (d / "in.txt") + "' --csv '" + (d / "no/a.csv") + "'", d).code, 7);
    EXPECT_EQ(d.files(), (std::set<std::string>{"in.txt"}));
  }
}

// The outputs are one result: when one of them cannot be written, none is (not even those
// whose folder is fine), and an output file from before is left as it was.
TEST(MorphologyTools, AnalyzeWritesAllOutputsOrNone) {
  const std::string in = "1 0 0 0\n1 2 0 0\n";
  {
    TempDir d;  // --json into a missing folder: no --csv either, the old a.csv untouched
    write(d / "in.txt", in);
    write(d / "a.csv", "old\n");
    const ToolRun r = run("analyze-morphology",
                          "'" + (d / "in.txt") + "' --csv '" + (d / "a.csv") + "' --json '" + (d / "no/a.json") +
                              "' --stats '" + (d / "s.json") + "'",
                          d);
    EXPECT_EQ(r.code, 7) << r.err;
    EXPECT_EQ(d.files(), (std::set<std::string>{"in.txt", "a.csv"}));
    EXPECT_EQ(slurp(d / "a.csv"), "old\n");
  }
  {
    TempDir d;  // --stats names a folder: found after the other two are complete
    write(d / "in.txt", in);
    fs::create_directories(d / "s.json");
    const ToolRun r = run("analyze-morphology",
                          "'" + (d / "in.txt") + "' --csv '" + (d / "a.csv") + "' --json '" + (d / "a.json") +
                              "' --stats '" + (d / "s.json") + "'",
                          d);
    EXPECT_EQ(r.code, 7) << r.err;
    EXPECT_EQ(r.err.rfind("analyze-morphology: ", 0), 0u) << r.err;
    EXPECT_EQ(d.files(), (std::set<std::string>{"in.txt", "s.json"}));
    EXPECT_TRUE(fs::is_empty(d / "s.json"));
  }
}

TEST(MorphologyTools, HelpAndVersionExitZero) {
  TempDir d;
  EXPECT_EQ(run("analyze-morphology", "--help", d).code, 0);
  EXPECT_EQ(run("analyze-morphology", "--version", d).code, 0);
  EXPECT_EQ(run("fit-fractal", "--help", d).code, 0);
  EXPECT_EQ(run("fit-fractal", "--version", d).code, 0);
  EXPECT_EQ(run("fit-fractal", "", d).code, 2);  // inputs and -o are required
}

// A chain of 3 in metres (a = 500 nm) and a monomer. By hand: chain R = 3a = 1.5e-6 m,
// Rg = sqrt(8/3) a; monomer R = a. d32 = 2 (27 + 1)/(9 + 1) a = 5.6 a. Outputs are identical
// bytes on a second run.
TEST(MorphologyTools, AnalyzeTextWritesAllOutputsDeterministically) {
  TempDir d;
  write(d / "in.txt", "units m\nradius 5e-7\n5 0 0 0\n5 1e-6 0 0\n5 2e-6 0 0\n9 1e-5 0 0\n");
  const std::string args = "'" + (d / "in.txt") + "' --csv '" + (d / "a.csv") + "' --json '" + (d / "a.json") +
                           "' --stats '" + (d / "s.json") + "' --realization r1 --event-index 300";
  const ToolRun first = run("analyze-morphology", args, d);
  ASSERT_EQ(first.code, 0) << first.err;
  const std::string csv = slurp(d / "a.csv"), js = slurp(d / "a.json"), st = slurp(d / "s.json");
  ASSERT_EQ(run("analyze-morphology", args, d).code, 0);
  EXPECT_EQ(slurp(d / "a.csv"), csv);
  EXPECT_EQ(slurp(d / "a.json"), js);
  EXPECT_EQ(slurp(d / "s.json"), st);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "population,realization,event,aggregate_id,P,n_bonds,mean_coordination,n_chains,mean_theta_deg,"
            "n_components,R_a,Rg_a,Rg_sphere_a,a1_a,a2_a,a3_a,AR,R_m,Rg_m,Rg_sphere_m,a1_m,a2_m,a3_m");
  const auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j["aggregates"].size(), 2u);
  const auto& c = j["aggregates"][0];
  EXPECT_EQ(c["aggregate_id"], 5);
  EXPECT_EQ(c["P"], 3);
  EXPECT_EQ(c["n_bonds"], 2);
  // 1e-12 relative: one conversion m -> a -> m and sums of three O(1) terms.
  EXPECT_NEAR(c["R_m"].get<double>(), 1.5e-6, 1.5e-18);
  EXPECT_NEAR(c["Rg_a"].get<double>(), std::sqrt(8.0 / 3.0), 1e-12);
  EXPECT_EQ(j["source"]["realization"], "r1");
  EXPECT_EQ(j["source"]["event"], 300);
  EXPECT_EQ(j["source"]["bonds"], "distance");
  const auto s = nlohmann::json::parse(st);
  EXPECT_NEAR(s["d32_a"].get<double>(), 5.6, 1e-12);
  EXPECT_NEAR(s["d32_m"].get<double>(), 5.6 * 5e-7, 1e-18);
  EXPECT_NEAR(s["monomer_fraction"].get<double>(), 0.5, 1e-15);
  EXPECT_EQ(s["ar_distribution"]["count"], 0);  // no aggregate with P >= 5
}

namespace {
// A per-aggregate table with only the columns fit-fractal needs: ln P = ln 1.4 + 2.0 ln(Rg/a)
// + N(0, 0.05^2), sizes from 3 to ~100, for realization `real` at `event`.
std::string power_law_table(const std::string& real, std::int64_t event, std::uint64_t seed, int n) {
  shearagg::Rng rng(seed, static_cast<std::uint64_t>(event), shearagg::StreamPurpose::Test);
  std::string s = "population,realization,event,aggregate_id,P,Rg_a,Rg_sphere_a\n";
  for (int i = 0; i < n; ++i) {
    const double rg = 1.5 * std::exp(1.9 * rng.uniform());
    const int P = static_cast<int>(std::lround(1.4 * rg * rg * std::exp(0.05 * rng.normal())));
    s += "A," + real + "," + std::to_string(event) + "," + std::to_string(i) + "," + std::to_string(P) + "," +
         std::to_string(rg) + "," + std::to_string(std::sqrt(rg * rg + 0.6)) + "\n";
  }
  return s;
}
}  // namespace

// End to end: three realizations, snapshots at events 100, 150 and 200. --every 100 drops the
// 150 tables, --min-size 8 the small aggregates. The count of used aggregates is checked
// against a count made here; d_f is near 2 (P rounded to integers: the slope moves by a few
// 0.01; 0.1 is a loose bound); the output does not depend on the order of the inputs.
TEST(MorphologyTools, FitFractalEndToEnd) {
  TempDir d;
  std::vector<std::string> files;
  std::size_t expect_used = 0;
  for (int r = 0; r < 3; ++r)
    for (std::int64_t ev : {100, 150, 200}) {
      const std::string f = d / ("t_" + std::to_string(r) + "_" + std::to_string(ev) + ".csv");
      const std::string t = power_law_table("seed" + std::to_string(r), ev, 10 + r, 60);
      write(f, t);
      files.push_back(f);
      if (ev % 100 == 0) {
        std::istringstream in(t);
        std::string line;
        std::getline(in, line);
        while (std::getline(in, line)) {
          std::vector<std::string> fld;
          std::stringstream ls(line);
          std::string x;
          while (std::getline(ls, x, ',')) fld.push_back(x);
          expect_used += std::stoi(fld[4]) >= 8;
        }
      }
    }
  std::string fwd, rev;
  for (const auto& f : files) fwd += "'" + f + "' ";
  for (auto it = files.rbegin(); it != files.rend(); ++it) rev += "'" + *it + "' ";
  const ToolRun fit = run("fit-fractal", fwd + "-o '" + (d / "fit.json") + "' --bootstrap 300", d);
  ASSERT_EQ(fit.code, 0) << fit.err;
  ASSERT_EQ(run("fit-fractal", rev + "-o '" + (d / "fit2.json") + "' --bootstrap 300", d).code, 0);
  const std::string out = slurp(d / "fit.json");
  EXPECT_TRUE(out == slurp(d / "fit2.json")) << "output depends on the order of the inputs";
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["n_aggregates"].get<std::size_t>(), expect_used);
  EXPECT_EQ(j["n_realizations"], 3);
  EXPECT_NEAR(j["d_f"].get<double>(), 2.0, 0.1);
  EXPECT_LE(j["ci_bootstrap_aggregates"]["d_f"]["lo"].get<double>(), j["d_f"].get<double>());
  EXPECT_GE(j["ci_bootstrap_aggregates"]["d_f"]["hi"].get<double>(), j["d_f"].get<double>());
  EXPECT_TRUE(j["ci_bootstrap_realizations"]["k_f"].is_object());
  EXPECT_EQ(j["data"]["P"].size(), expect_used);
  EXPECT_EQ(j["fit_line"]["rg_a"].size(), 50u);
  // --every 0 uses the event-150 tables too.
  ASSERT_EQ(run("fit-fractal", fwd + "-o '" + (d / "fit3.json") + "' --bootstrap 50 --every 0", d).code, 0);
  EXPECT_GT(nlohmann::json::parse(slurp(d / "fit3.json"))["n_aggregates"].get<std::size_t>(), expect_used);
}

TEST(MorphologyTools, FitFractalBadInputFailsCleanly) {
  struct Case {
    std::string name;
    std::vector<std::string> tables;
    std::string extra;
    int code;
  };
  const std::string hdr = "population,realization,event,aggregate_id,P,Rg_a,Rg_sphere_a\n";
  const std::string good = power_law_table("r", 100, 1, 30);
  const std::vector<Case> cases = {
      {"malformed row", {hdr + "A,r,100,1,9,2.5\n"}, "", 3},
      {"not a table", {"1 0 0 0\n1 2 0 0\n"}, "", 3},
      {"bad number", {hdr + "A,r,100,1,9,x,2.6\n"}, "", 3},
      {"too few aggregates", {hdr + "A,r,100,1,9,2.5,2.6\nA,r,100,2,12,3,3.1\n"}, "", 3},
      {"unknown event", {hdr + "A,r,-1,1,9,2.5,2.6\n"}, "", 6},
      {"same snapshot twice", {good, good}, "", 6},
      {"mixed populations", {good, power_law_table("r2", 100, 2, 30).replace(hdr.size(), 1, "B")}, "", 6},
      {"bad option", {good}, "--every -5", 2},
      {"bad confidence", {good}, "--confidence 1.5", 2},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    TempDir d;
    std::string args;
    std::set<std::string> expect;
    for (std::size_t k = 0; k < c.tables.size(); ++k) {
      const std::string f = "t" + std::to_string(k) + ".csv";
      write(d / f, c.tables[k]);
      args += "'" + (d / f) + "' ";
      expect.insert(f);
    }
    const ToolRun r = run("fit-fractal", args + "-o '" + (d / "fit.json") + "' --bootstrap 20 " + c.extra, d);
    EXPECT_EQ(r.code, c.code);
    EXPECT_EQ(r.err.rfind("fit-fractal: ", 0), 0u) << r.err;
    EXPECT_EQ(d.files(), expect);
  }
}

// The same input file given twice, under any name, is a usage error (exit 2, nothing
// written): it would count every aggregate twice. A copy under another name holds the same
// (realization, event) and is a mismatch (exit 6), as for any two files of one snapshot.
TEST(MorphologyTools, FitFractalRefusesTheSameInputTwice) {
  TempDir d;
  write(d / "t.csv", power_law_table("r", 100, 1, 30));
  write(d / "copy.csv", slurp(d / "t.csv"));
  fs::create_symlink(d / "t.csv", d / "link.csv");
  fs::create_hard_link(d / "t.csv", d / "hard.csv");
  const std::string out = " -o '" + (d / "fit.json") + "' --bootstrap 20";
  for (const std::string second : {"t.csv", "./t.csv", "link.csv", "hard.csv"}) {
    SCOPED_TRACE(second);
    const ToolRun r = run("fit-fractal", "'" + (d / "t.csv") + "' '" + second + "'" + out, d);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("given twice"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "fit.json"));
  }
  EXPECT_EQ(run("fit-fractal", "'" + (d / "t.csv") + "' '" + (d / "copy.csv") + "'" + out, d).code, 6);
  EXPECT_FALSE(fs::exists(d / "fit.json"));
  const ToolRun once = run("fit-fractal", "'" + (d / "t.csv") + "'" + out, d);
  EXPECT_EQ(once.code, 0) << once.err;
}

// HDF5 population snapshot in, through the project's writer: source fields come from the
// snapshot (seed -> realization, next_event -> event, a from the units), bonds are the stored ones.
TEST(MorphologyTools, AnalyzeAndFitReadSnapshots) {
  TempDir d;
  std::vector<std::string> snaps;
  for (int ev : {100, 200}) {
    shearagg::Population pop;
    pop.units = shearagg::Units::from_physical(5e-7, 10.0, 1e-3);
    pop.viscosity = 1e-3;
    pop.delta_v = 1e6;
    pop.n0 = 200;
    pop.seed = 42;
    pop.population_label = "A";
    pop.next_event = ev;
    pop.time = 0.5 * ev;
    for (int k = 0; k < 6; ++k) {
      auto a = tg::random_tree(8 + 7 * k + ev / 100, 3 + k, k);
      pop.aggregates.push_back(a);
    }
    auto c = tg::chain(4);
    c.id = 10;
    pop.aggregates.push_back(c);
    pop.next_id = 11;
    const std::string f = d / ("snap_" + std::to_string(ev) + ".h5");
    shearagg::write_population(f, pop);
    snaps.push_back(f);
  }
  const ToolRun an = run("analyze-morphology",
                         "'" + snaps[0] + "' --json '" + (d / "a.json") + "' --stats '" + (d / "s.json") + "'", d);
  ASSERT_EQ(an.code, 0) << an.err;
  const auto j = nlohmann::json::parse(slurp(d / "a.json"));
  EXPECT_EQ(j["source"]["kind"], "snapshot");
  EXPECT_EQ(j["source"]["realization"], "42");
  EXPECT_EQ(j["source"]["event"], 100);
  EXPECT_EQ(j["source"]["population"], "A");
  EXPECT_EQ(j["source"]["bonds"], "stored");
  EXPECT_NEAR(j["source"]["radius_m"].get<double>(), 5e-7, 1e-20);
  const auto& ch = j["aggregates"][6];  // chain of 4: R = 4a, <n_c> = 3/2 (hand, see test_measures)
  EXPECT_EQ(ch["P"], 4);
  EXPECT_NEAR(ch["R_a"].get<double>(), 4.0, 1e-9);  // 1e-9: SI round trip through the file
  EXPECT_NEAR(ch["mean_coordination"].get<double>(), 1.5, 1e-15);
  const ToolRun fit =
      run("fit-fractal", "'" + snaps[0] + "' '" + snaps[1] + "' -o '" + (d / "fit.json") + "' --bootstrap 50", d);
  ASSERT_EQ(fit.code, 0) << fit.err;
  const auto f = nlohmann::json::parse(slurp(d / "fit.json"));
  EXPECT_EQ(f["n_aggregates"], 12);  // 6 trees with P >= 8 in each snapshot; the chain of 4 is too small
  EXPECT_EQ(f["n_realizations"], 1);
  EXPECT_TRUE(f["ci_bootstrap_realizations"]["d_f"].is_null());
  // An HDF5 file that is not a shearagg file is an input error.
  {
    write(d / "trunc.h5", slurp(snaps[0]).substr(0, 200));
    EXPECT_EQ(run("analyze-morphology", "'" + (d / "trunc.h5") + "' --csv '" + (d / "x.csv") + "'", d).code, 3);
    EXPECT_FALSE(fs::exists(d / "x.csv"));
  }
}

// CLI conventions (docs/tools.md): fit-fractal's output is -o or --out; the old --output
// and analyze-morphology's old --event (an event count, while --event is an event file in
// dem-encounter) are usage errors that name the new option, with no output written.
TEST(MorphologyTools, RenamedOptionsAreRefusedNamingTheirNewName) {
  TempDir d;
  write(d / "t.csv", power_law_table("r0", 100, 3, 40));
  const std::string in = "'" + (d / "t.csv") + "' --bootstrap 20 ";
  for (const std::string o : {"-o", "--out"}) {
    const ToolRun r = run("fit-fractal", in + o + " '" + (d / ("fit" + o + ".json")) + "'", d);
    EXPECT_EQ(r.code, 0) << o << ": " << r.err;
    EXPECT_TRUE(fs::exists(d / ("fit" + o + ".json"))) << o;
  }
  ToolRun r = run("fit-fractal", in + "--output '" + (d / "old.json") + "'", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("fit-fractal: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("-o/--out"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "old.json"));

  write(d / "in.txt", "1 0 0 0\n1 2 0 0\n");
  r = run("analyze-morphology", "'" + (d / "in.txt") + "' --csv '" + (d / "a.csv") + "' --event 300", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("analyze-morphology: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("--event-index"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "a.csv"));
  r = run("analyze-morphology", "'" + (d / "in.txt") + "' --csv '" + (d / "a.csv") + "' --event-index 300", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(d / "a.csv").find(",300,"), std::string::npos) << "the event column carries the index given";
}
