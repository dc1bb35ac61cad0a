// Build-time generator (lib/hydro/CMakeLists.txt): computes the coefficient series of the
// two-sphere resistance functions from the recurrences (compute_series_table, ~0.4 s) and
// writes them (c_m and the remainders r_m) as a C++ source, every double as a hexadecimal floating-point literal (%a:
// exact to the bit), defining compiled_series_table() (resistance_functions_series.hpp).
// Usage: gen_resistance_table OUT.cpp
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "hydro/resistance_functions_series.hpp"

namespace {

std::string hex(double v) {
  if (!std::isfinite(v)) throw std::runtime_error("non-finite series coefficient");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace shearagg::hydro;
  if (argc != 2) {
    std::fprintf(stderr, "usage: gen_resistance_table OUT.cpp\n");
    return 2;
  }
  try {
    const SeriesTable t = compute_series_table();
    std::string out =
        "// Generated at build time by gen_resistance_table (lib/hydro/gen_resistance_table.cpp)\n"
        "// from compute_series_table(): the coefficient series of the two-sphere resistance\n"
        "// functions, to the bit. Do not edit.\n"
        "#include \"hydro/resistance_functions_series.hpp\"\n\n"
        "namespace shearagg::hydro {\n\nnamespace {\n\n";
    for (int f = 0; f < kFamilies; ++f)
      for (int w = 0; w < 2; ++w) {
        for (const char* which : {"C", "R"}) {
          out += std::string("const double k") + which + "_" + std::to_string(f) + "_" + std::to_string(w) + "[] = {";
          const auto& c = which[0] == 'C' ? t.f[f][w].c : t.f[f][w].r;
          for (std::size_t m = 0; m < c.size(); ++m) out += (m % 4 == 0 ? "\n    " : " ") + hex(c[m]) + ",";
          out += "\n};\n";
        }
      }
    out +=
        "\nstruct Row {\n  int parity;\n  double pref, g1, g2, g3;\n  const double *c, *r;\n  std::size_t n;\n};\n"
        "const Row kRows[kFamilies][2] = {\n";
    for (int f = 0; f < kFamilies; ++f) {
      out += "    {";
      for (int w = 0; w < 2; ++w) {
        const FunctionSeries& s = t.f[f][w];
        if (s.r.size() != s.c.size()) throw std::runtime_error("c and r of different lengths");
        const std::string fw = std::to_string(f) + "_" + std::to_string(w);
        out += std::string(w ? ", " : "") + "{" + std::to_string(s.parity) + ", " + hex(s.pref) + ", " + hex(s.g1) +
               ", " + hex(s.g2) + ", " + hex(s.g3) + ", kC_" + fw + ", kR_" + fw + ", sizeof kC_" + fw +
               " / sizeof(double)}";
      }
      out += "},  // family " + std::to_string(f) + " (Family enum order)\n";
    }
    out +=
        "};\n\n}  // namespace\n\n"
        "const SeriesTable& compiled_series_table() {\n"
        "  static const SeriesTable table = [] {\n"
        "    SeriesTable t;\n"
        "    for (int f = 0; f < kFamilies; ++f)\n"
        "      for (int w = 0; w < 2; ++w) {\n"
        "        const Row& r = kRows[f][w];\n"
        "        FunctionSeries& s = t.f[f][w];\n"
        "        s.parity = r.parity;\n"
        "        s.pref = r.pref;\n"
        "        s.g1 = r.g1;\n"
        "        s.g2 = r.g2;\n"
        "        s.g3 = r.g3;\n"
        "        s.c.assign(r.c, r.c + r.n);\n"
        "        s.r.assign(r.r, r.r + r.n);\n"
        "      }\n"
        "    return t;\n"
        "  }();\n"
        "  return table;\n"
        "}\n\n"
        "}  // namespace shearagg::hydro\n";
    // Written beside and renamed, so that an interrupted build leaves no partial source.
    const std::string tmp = std::string(argv[1]) + ".tmp";
    std::FILE* fp = std::fopen(tmp.c_str(), "w");
    if (!fp || std::fputs(out.c_str(), fp) < 0 || std::fclose(fp) != 0 || std::rename(tmp.c_str(), argv[1]) != 0) {
      std::fprintf(stderr, "gen_resistance_table: cannot write %s\n", argv[1]);
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gen_resistance_table: %s\n", e.what());
    return 1;
  }
  return 0;
}
