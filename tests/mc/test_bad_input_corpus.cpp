// Issue 12, "Tests": the bad-input corpus. Every command line of every tool (kTools, one
// line each) meets every class of bad input (kClasses, one line each) in every input slot
// it has, then the output classes (an output that names an input, an output folder that
// is missing or not writable) and the bad option values (kOptions, one line each). Each
// case checks the exit code of docs/tools.md, the one-line message "tool: ..." naming the
// file (or the option) and, for the content classes, the item, that no output file (nor a
// temporary) is left, and that the inputs are unchanged. The good command lines are run
// first and must succeed, so every failure below is caused by the one bad input.
// A new tool, class or option case is one more line of its table.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>

#include "tool_runner.hpp"

using shearagg::testing::run_tool;
using shearagg::testing::slurp;
namespace fs = std::filesystem;

namespace {

// ------------------------------------------------------------------ the inputs
enum class Kind { Config, Event, Probe, Snapshot, Encounter, Text, Table, Any };

// A placeholder of a command line, the kind of file it takes and the good file.
struct Slot {
  const char* placeholder;
  Kind kind;
  const char* good;
};
const Slot kSlots[] = {
    {"{config}", Kind::Config, "run.json"},
    {"{snapshot}", Kind::Snapshot, "s0.h5"},
    {"{event}", Kind::Event, "e0.json"},
    {"{encounter}", Kind::Encounter, "r0.h5"},
    {"{text}", Kind::Text, "my.txt"},
    {"{table}", Kind::Table, "t.csv"},
    {"{probe}", Kind::Probe, "probe.json"},
    {"{input}", Kind::Any, "s0.h5"},  // analyze-morphology: snapshot, encounter or text (sniffed)
    {"{input-text}", Kind::Any, "my.txt"},
};

// ------------------------------------------------------------------ the tools
struct ToolLine {
  const char* tool;
  const char* args;     // with placeholders; {out} is the output
  const char* out_ext;  // extension of the output
};
const ToolLine kTools[] = {
    {"population-update", "--init --config {config} -o {out}", "h5"},
    {"population-update", "--init --config {config} --aggregates {text} -o {out}", "h5"},
    {"population-update", "--config {config} --snapshot {snapshot} --event {event} --encounter {encounter} -o {out}",
     "h5"},
    {"mc-schedule", "--config {config} --snapshot {snapshot} -o {out}", "json"},
    {"mc-schedule", "--config {config} --snapshot {snapshot} --pair 0 1 --offset 0 1e-6 -5e-6 -o {out}", "json"},
    {"dem-encounter", "--quiet --config {config} --snapshot {snapshot} --event {event} -o {out}", "h5"},
    {"analyze-morphology", "{input} --csv {out}", "csv"},
    {"analyze-morphology", "{input-text} --stats {out}", "json"},
    {"fit-fractal", "{table} -o {out} --bootstrap 20", "json"},
    {"stokes-probe", "{probe} -o {out}", "json"},
};

// ------------------------------------------------------------------ the classes of bad input
struct Bad {
  std::string bytes;
  int code;
  std::string item;  // also named in the message ("" = the file name suffices)
};
using Make = std::function<std::optional<Bad>(Kind, const std::string& good)>;

bool is_json(Kind k) { return k == Kind::Config || k == Kind::Event || k == Kind::Probe; }
bool is_hdf5(const std::string& b) { return b.rfind("\x89HDF", 0) == 0; }
int code_of(Kind k) { return k == Kind::Config ? 4 : 3; }  // a configuration that is not one: exit 4
std::string after_brace(const std::string& good, const std::string& member) {
  return "{" + member + ", " + good.substr(good.find('{') + 1);
}
// `"key": value` with the (scalar) value replaced.
std::string replace_value(const std::string& good, const std::string& key, const std::string& value) {
  const std::string k = "\"" + key + "\": ";
  const size_t at = good.find(k);
  if (at == std::string::npos) ADD_FAILURE() << key << " not in " << good;
  const size_t from = at + k.size(), to = good.find_first_of(",\n}", from);
  return good.substr(0, from) + value + good.substr(to);
}
// What a cut-off file looks like: HDF5 and JSON lose their second half, a text or CSV
// file its last field (a cut at a line end would leave a valid shorter file).
std::string truncated(Kind k, const std::string& good) {
  if (is_hdf5(good) || is_json(k)) return good.substr(0, good.size() / 2);
  return good.substr(0, good.find_last_of(" ,"));
}

struct InputClass {
  const char* name;
  bool missing;  // the file does not exist
  Make make;     // the bad content for a slot of this kind; nullopt: the class does not apply
};
const InputClass kClasses[] = {
    {"missing file", true,
     [](Kind, const std::string&) {
       return std::optional<Bad>(Bad{"", 3, ""});
     }},
    {"empty file", false,
     [](Kind k, const std::string&) {
       return std::optional<Bad>(Bad{"", code_of(k), ""});
     }},
    {"not HDF5/JSON", false,
     [](Kind k, const std::string&) {
       return std::optional<Bad>(Bad{"this is not a shearagg file\n", code_of(k), ""});
     }},
    {"truncated", false,
     [](Kind k, const std::string& g) {
       return std::optional<Bad>(Bad{truncated(k, g), code_of(k), ""});
     }},
    {"another kind of file", false,
     [](Kind k, const std::string&) -> std::optional<Bad> {
       switch (k) {
         case Kind::Snapshot:
           return Bad{slurp("r0.h5"), 3, "@format"};
         case Kind::Encounter:
           return Bad{slurp("s0.h5"), 3, "@format"};
         case Kind::Config:
           return Bad{slurp("e0.json"), 4, "unknown key"};
         case Kind::Event:
           return Bad{slurp("run.json"), 3, "format"};
         case Kind::Probe:
           return Bad{slurp("run.json"), 3, "config_version"};
         case Kind::Text:
           return Bad{slurp("s0.h5"), 3, ""};
         case Kind::Table:
           return Bad{slurp("e0.json"), 3, ""};
         case Kind::Any:
           return std::nullopt;  // every kind is welcome there
       }
       return std::nullopt;
     }},
    {"unknown key", false,
     [](Kind k, const std::string& g) -> std::optional<Bad> {
       if (!is_json(k)) return std::nullopt;
       return Bad{after_brace(g, "\"zz_unknown\": 1"), code_of(k), "zz_unknown"};
     }},
    {"wrong type", false,
     [](Kind k, const std::string& g) -> std::optional<Bad> {
       if (k == Kind::Config) return Bad{after_brace(g, R"("mc": {"eps_monomer": "one"})"), 4, "mc.eps_monomer"};
       if (k == Kind::Event) return Bad{replace_value(g, "eps", "\"half\""), 3, "eps"};
       if (k == Kind::Probe) return Bad{after_brace(g, R"("shear_rate": "fast")"), 3, "shear_rate"};
       return std::nullopt;
     }},
    {"number out of range", false,
     [](Kind k, const std::string& g) -> std::optional<Bad> {
       if (k == Kind::Config)
         return Bad{after_brace(g, R"("interactions": {"hamaker": 1e400})"), 4, "interactions.hamaker"};
       if (k == Kind::Event) return Bad{replace_value(g, "eps", "1e400"), 3, "eps"};
       if (k == Kind::Probe) return Bad{after_brace(g, R"("shear_rate": 1e400)"), 3, "shear_rate"};
       return std::nullopt;
     }},
    {"integer out of range", false,
     [](Kind k, const std::string& g) -> std::optional<Bad> {
       if (k == Kind::Config) return Bad{replace_value(g, "n0", "1e30"), 4, "system.n0"};
       if (k == Kind::Event) return Bad{replace_value(g, "event_index", "1e30"), 3, "event_index"};
       return std::nullopt;
     }},
    {"duplicate key", false,
     [](Kind k, const std::string& g) -> std::optional<Bad> {
       if (k == Kind::Config) return Bad{after_brace(g, R"("seed": 3)"), 4, "seed"};
       if (k == Kind::Event) return Bad{after_brace(g, R"("kernel": "encounter")"), 3, "kernel"};
       if (k == Kind::Probe) return Bad{after_brace(g, R"("positions": [[0,0,0]])"), 3, "positions"};
       return std::nullopt;
     }},
    {"non-finite coordinate", false,
     [](Kind, const std::string& g) -> std::optional<Bad> {
       const size_t at = g.find("1.41421356");
       if (is_hdf5(g) || at == std::string::npos) return std::nullopt;
       return Bad{g.substr(0, at) + "nan" + g.substr(at + 10), 3, ":3:"};
     }},
    {"overlapping particles", false,
     [](Kind, const std::string& g) -> std::optional<Bad> {
       const std::string second = "4 0 1.41421356 1.41421356";
       const size_t at = g.find(second);
       if (is_hdf5(g) || at == std::string::npos) return std::nullopt;
       return Bad{g.substr(0, at) + "4 0 0.5 0.5" + g.substr(at + second.size()), 3, "overlap"};
     }},
};

// ------------------------------------------------------------------ bad option values
struct OptionCase {
  const char* tool;
  const char* args;               // good inputs; {out} the output
  const char* needle;             // the option named in the message
  const char* extra_output = "";  // another file that must not appear
};
const OptionCase kOptions[] = {
    {"population-update", "--config run.json --aggregates my.txt -o {out}", "--init"},
    {"population-update", "--init --config run.json --snapshot s0.h5 -o {out}", "--snapshot"},
    {"population-update", "--config run.json --snapshot s0.h5 --event e0.json -o {out}", "--encounter"},
    {"population-update", "--init --config run.json -o {out} --bogus", "--bogus"},
    {"population-update", "--init --config run.json", "--out"},
    {"mc-schedule", "--config run.json --snapshot s0.h5 --pair 0 0 --offset 0 1e-6 -5e-6 -o {out}", "--pair"},
    {"mc-schedule", "--config run.json --snapshot s0.h5 --pair 0 1 --offset 0 nan -5e-6 -o {out}", "--offset"},
    {"mc-schedule", "--config run.json --snapshot s0.h5 --pair 0 1 -o {out}", "--offset"},
    {"mc-schedule", "--config run.json --snapshot s0.h5 -o {out} --bogus", "--bogus"},
    {"dem-encounter",
     "--config run.json --snapshot s0.h5 --event e0.json -o {out} --model stokesian --trajectory t.xyz --stride 0",
     "--stride", "t.xyz"},
    {"dem-encounter",
     "--config run.json --snapshot s0.h5 --event e0.json -o {out} --model stokesian --trajectory t.xyz --stride -3",
     "--stride", "t.xyz"},
    {"dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json -o {out} --model stokesian --duration nan",
     "--duration"},
    {"dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json -o {out} --model stokesian --duration inf",
     "--duration"},
    {"dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json -o {out} --model stokesian --duration 0",
     "--duration"},
    {"dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json -o {out} --model stokesian --duration 1e9",
     "--duration"},
    {"dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json -o {out} --model viscous", "--model"},
    {"dem-encounter",
     "--config run.json --snapshot s0.h5 --event e0.json -o {out} --model stokesian --trajectory t.vtk", "t.vtk",
     "t.vtk"},
    {"dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json -o {out} --trajectory t.xyz", "--trajectory",
     "t.xyz"},
    {"dem-encounter", "--config run.json --snapshot s0.h5 --event e0.json -o {out} --aggregate 0", "--aggregate-id"},
    {"dem-encounter", "--config run.json --snapshot s0.h5 --single --aggregate-id 0 -o {out}", "--duration"},
    {"dem-encounter", "--config run.json --snapshot s0.h5 -o {out}", "--event"},
    {"analyze-morphology", "my.txt --csv {out} --bond-tol 1", "--bond-tol"},
    {"analyze-morphology", "my.txt --csv {out} --max-overlap -0.1", "--max-overlap"},
    {"analyze-morphology", "my.txt --csv {out} --ar-bin-width 0", "--ar-bin-width"},
    {"analyze-morphology", "my.txt --csv {out} --ar-min-size 0", "--ar-min-size"},
    {"analyze-morphology", "my.txt --csv {out} --radius -1", "--radius"},
    {"analyze-morphology", "my.txt --csv {out} --format xyz", "--format"},
    {"analyze-morphology", "my.txt --csv {out} --event 3", "--event-index"},
    {"analyze-morphology", "my.txt", "--csv"},
    {"fit-fractal", "t.csv -o {out} --bootstrap 0", "--bootstrap"},
    {"fit-fractal", "t.csv -o {out} --min-size 1", "--min-size"},
    {"fit-fractal", "t.csv -o {out} --every -1", "--every"},
    {"fit-fractal", "t.csv -o {out} --confidence 1.5", "--confidence"},
    {"fit-fractal", "t.csv -o {out} --rg centre", "--rg"},
    {"fit-fractal", "t.csv --output {out}", "-o/--out"},
    {"stokes-probe", "probe.json --output {out}", "-o/--out"},
    {"stokes-probe", "probe.json -o {out} --bogus", "--bogus"},
};

// ------------------------------------------------------------------ the fixture
std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}
std::vector<const Slot*> slots_of(const std::string& args) {
  std::vector<const Slot*> out;
  for (const Slot& s : kSlots)
    if (args.find(s.placeholder) != std::string::npos) out.push_back(&s);
  return out;
}
std::string with_good_inputs(std::string args) {
  for (const Slot& s : kSlots) args = replace_all(args, s.placeholder, s.good);
  return args;
}
std::string ext_of(const std::string& f) { return f.substr(f.rfind('.')); }

class BadInputCorpus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(shearagg::testing::scratch_dir("bad-input-corpus"));
    auto put = [](const std::string& f, const std::string& b) {
      std::ofstream(*dir_ + "/" + f, std::ios::binary) << b;
    };
    // Population B, ballistic (fast), N0 = 3: the three monomers of --init, or the dimer
    // and monomer of my.txt.
    put("run.json",
        R"({"config_version": 1, "population": "B", "seed": 3, "system": {"n0": 3}, "dem": {"model": "ballistic"}})");
    put("my.txt", "# a dimer in the y-z plane and a monomer\n4 0 0 0\n4 0 1.41421356 1.41421356\n9 0 0 0\n");
    put("probe.json", R"({"positions": [[0,0,0],[3,0,0]]})");
    // A morphology table of the columns fit-fractal reads: P = 1.4 (Rg/a)^2, 12 aggregates.
    std::string t = "population,realization,event,aggregate_id,P,Rg_a,Rg_sphere_a\n";
    for (int k = 0; k < 12; ++k) {
      const double rg = 2.0 + 0.5 * k;
      t += "B,r0,100," + std::to_string(k) + "," + std::to_string(static_cast<int>(1.4 * rg * rg + 0.5)) + "," +
           std::to_string(rg) + "," + std::to_string(std::sqrt(rg * rg + 0.6)) + "\n";
    }
    put("t.csv", t);
    for (const char* cmd : {"population-update --init --config run.json -o s0.h5",
                            "mc-schedule --config run.json --snapshot s0.h5 -o e0.json",
                            "dem-encounter --quiet --config run.json --snapshot s0.h5 --event e0.json -o r0.h5"}) {
      const std::string c(cmd);
      const auto r = run_tool(c.substr(0, c.find(' ')), c.substr(c.find(' ') + 1), *dir_);
      ASSERT_EQ(r.code, 0) << cmd << ": " << r.err;
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  void SetUp() override {
    ASSERT_EQ(::chdir(dir_->c_str()), 0);  // the class makers read the good files by name
    for (const Slot& s : kSlots) good_[s.good] = slurp(s.good);
  }
  std::string p(const std::string& f) const { return *dir_ + "/" + f; }

  // Runs `tool args`; expects `code`, one line "tool: ..." naming each needle, no `out`,
  // no new file in the folder, every good input unchanged.
  void expect_refused(const std::string& tool, const std::string& args, int code,
                      const std::vector<std::string>& needles, const std::string& out,
                      const std::string& extra_output = "") {
    SCOPED_TRACE(tool + " " + args);
    const int before = shearagg::testing::count_files(*dir_);
    const auto r = run_tool(tool, args, *dir_);
    ++cases_;
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_EQ(r.err.rfind(tool + ": ", 0), 0u) << "one error format 'tool: message': " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    for (const auto& n : needles) {
      if (n.empty()) continue;
      EXPECT_NE(r.err.find(n), std::string::npos) << "'" << n << "' not named in: " << r.err;
    }
    if (!out.empty()) {
      EXPECT_FALSE(fs::exists(p(out))) << out << " must not be written";
    }
    if (!extra_output.empty()) {
      EXPECT_FALSE(fs::exists(p(extra_output))) << extra_output << " must not be written";
    }
    EXPECT_EQ(shearagg::testing::count_files(*dir_), before) << "no output or temporary file may be left";
    for (const auto& [f, bytes] : good_) EXPECT_EQ(slurp(p(f)), bytes) << f << " changed";
  }

  static std::string* dir_;
  std::map<std::string, std::string> good_;
  int cases_ = 0;
};
std::string* BadInputCorpus::dir_ = nullptr;

}  // namespace

TEST_F(BadInputCorpus, GoodCommandLinesSucceed) {
  for (const ToolLine& t : kTools) {
    const std::string out = std::string("good.") + t.out_ext;
    const std::string args = replace_all(with_good_inputs(t.args), "{out}", out);
    const auto r = run_tool(t.tool, args, *dir_);
    EXPECT_EQ(r.code, 0) << t.tool << " " << args << ": " << r.err;
    EXPECT_TRUE(fs::exists(p(out))) << t.tool << " " << args;
    fs::remove(p(out));
  }
}

TEST_F(BadInputCorpus, EveryToolRefusesEveryClassOfBadInputInEverySlot) {
  int bad_file = 0;
  for (const ToolLine& t : kTools)
    for (const Slot* slot : slots_of(t.args))
      for (const InputClass& c : kClasses) {
        const std::optional<Bad> bad = c.make(slot->kind, good_.at(slot->good));
        if (!bad) continue;
        SCOPED_TRACE(std::string(c.name) + " as " + slot->placeholder);
        const std::string name = (c.missing ? "missing" : "bad") + std::to_string(bad_file++) + ext_of(slot->good);
        if (!c.missing) std::ofstream(p(name), std::ios::binary) << bad->bytes;
        std::string args = replace_all(t.args, slot->placeholder, name);
        const std::string out = std::string("out.") + t.out_ext;
        args = replace_all(with_good_inputs(args), "{out}", out);
        expect_refused(t.tool, args, bad->code, {name, bad->item}, out);
        fs::remove(p(name));
      }
  RecordProperty("cases", cases_);
  EXPECT_GT(cases_, 100) << "the corpus runs every tool against every class";
}

TEST_F(BadInputCorpus, EveryToolRefusesAnOutputThatIsAnInputOrCannotBeWritten) {
  fs::create_directories(p("ro"));
  fs::permissions(p("ro"), fs::perms::owner_read | fs::perms::owner_exec);
  // root writes into a read-only folder anyway: that class is only checked as a user.
  const bool as_root = ::geteuid() == 0;
  for (const ToolLine& t : kTools) {
    const std::string args = with_good_inputs(t.args);
    for (const Slot* slot : slots_of(t.args))  // the output names an input: exit 2, the input kept
      expect_refused(t.tool, replace_all(args, "{out}", slot->good), 2, {slot->good, "input file"}, "");
    const std::string name = std::string("x.") + t.out_ext;
    expect_refused(t.tool, replace_all(args, "{out}", "nowhere/" + name), 7, {"nowhere", "does not exist"}, "");
    EXPECT_FALSE(fs::exists(p("nowhere")));
    if (!as_root) {
      expect_refused(t.tool, replace_all(args, "{out}", "ro/" + name), 7, {"ro", "not writable"}, "");
      EXPECT_TRUE(fs::is_empty(p("ro")));
    }
  }
  fs::permissions(p("ro"), fs::perms::owner_all);
  fs::remove_all(p("ro"));
}

TEST_F(BadInputCorpus, EveryToolRefusesBadOptionValues) {
  for (const OptionCase& o : kOptions) {
    const std::string out = "opt.out";
    expect_refused(o.tool, replace_all(o.args, "{out}", out), 2, {o.needle}, out, o.extra_output);
  }
}
