#include "morphology/input.hpp"

#include "core/error.hpp"
#include "population/encounter.hpp"
#include "population/snapshot_io.hpp"

namespace shearagg::morphology {

LoadedInput load_aggregates(const std::string& path, const LoadOptions& opt) {
  InputFormat fmt = opt.format;
  LoadedInput out;
  out.source.path = path;
  out.source.geometry = opt.text.geometry;
  if (fmt == InputFormat::Auto) {
    if (!is_hdf5_file(path)) {
      fmt = InputFormat::Text;
    } else {
      fmt = project_file_kind(path) == ProjectFileKind::Snapshot ? InputFormat::Snapshot : InputFormat::Encounter;
    }
  }
  if (fmt != InputFormat::Text) {
    if (opt.text.units || opt.text.radius_m)
      fail(ErrorKind::Usage, path + ": --units and --radius apply to text input only (HDF5 files store their units)");
    out.source.bonds = "stored";
    out.source.realization = "default";
    if (fmt == InputFormat::Snapshot) {
      Population pop = read_population(path);
      out.source.kind = "snapshot";
      out.source.population = pop.population_label;
      out.source.realization = std::to_string(pop.seed);
      out.source.event = pop.next_event;
      out.source.time = pop.time;
      out.source.time_s = pop.time * pop.units.time;
      out.source.radius_m = pop.units.length;
      out.aggregates = std::move(pop.aggregates);
    } else {
      EncounterResult r = read_encounter(path);
      out.source.kind = "encounter";
      out.source.population = r.population;
      out.source.event = r.event_index + 1;  // events completed once this encounter is applied
      out.source.radius_m = r.units.length;
      out.aggregates = std::move(r.aggregates);
    }
  } else {
    TextImport t = read_aggregate_text(path, opt.text);
    out.source.kind = "text";
    out.source.realization = "default";
    out.source.radius_m = t.radius_m;
    out.source.bonds = t.bonds_from_file ? "file" : "distance";
    out.aggregates = std::move(t.aggregates);
  }
  if (opt.realization) out.source.realization = *opt.realization;
  if (opt.event) out.source.event = *opt.event;
  check_label("realization label", out.source.realization);
  check_label("population label", out.source.population);
  return out;
}

}  // namespace shearagg::morphology
