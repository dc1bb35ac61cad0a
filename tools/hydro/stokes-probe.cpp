// stokes-probe: Stokesian dynamics of one configuration, JSON in, JSON out
// (docs/hydro.md). A thin main: parse, call shearagg::hydro::run_probe, print.
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "core/atomic_file.hpp"
#include "core/json_text.hpp"
#include "hydro/probe.hpp"
#include "tool_main.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "stokes-probe: velocities, angular velocities, stresslets and rigid-group motion of N equal spheres in the "
      "shear u = gammadot y e_z (FTS Stokesian dynamics, docs/model.md section 3). Input JSON keys: positions "
      "(required), "
      "groups, forces, torques, shear_rate, params; see docs/hydro.md."};
  shearagg::add_standard_flags(app);
  std::string input = "-", output = "-";
  app.add_option("input", input, "input JSON file ('-' = stdin)");
  app.add_option("-o,--out", output, "output JSON file ('-' = stdout)");
  shearagg::add_renamed_option(app, "--output", "-o/--out");
  return shearagg::run_tool(app, "stokes-probe", argc, argv, [&] {
    shearagg::require_distinct_paths({input}, {output});
    std::string text;
    if (input == "-") {
      text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    } else {
      text = shearagg::read_text_file(input);
    }
    const std::string source = input == "-" ? std::string("<stdin>") : input;
    const nlohmann::json in = shearagg::parse_json_text(text, source, shearagg::ErrorKind::Input);
    const std::string out = shearagg::hydro::run_probe(in, source).dump(2) + "\n";
    if (output == "-") {
      std::cout << out;
    } else {
      shearagg::write_text_atomically(output, out);
    }
  });
}
