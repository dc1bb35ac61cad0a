// Shared helpers of the hydro tests: reading the copied reference tables.
#pragma once
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace shearagg::hydro::testing {

// Whitespace-separated numeric rows of a tests/data file ('#' lines skipped). Tokens
// that are not numbers (case names) are kept in `label`.
struct Row {
  std::string label;
  std::vector<double> v;
};

inline std::vector<Row> read_rows(const std::string& name) {
  std::ifstream in(std::string(SHEARAGG_TEST_DATA) + "/hydro/" + name);
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Row r;
    std::string tok;
    while (ss >> tok) {
      try {
        size_t pos = 0;
        const double d = std::stod(tok, &pos);
        if (pos == tok.size()) {
          r.v.push_back(d);
          continue;
        }
      } catch (...) {
      }
      r.label = tok;
    }
    rows.push_back(r);
  }
  return rows;
}

}  // namespace shearagg::hydro::testing
