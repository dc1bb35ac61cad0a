#include "handmade/handmade.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "contact/force_field.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/result_check.hpp"
#include "mc/monte_carlo.hpp"
#include "morphology/text_import.hpp"
#include "population/geometry.hpp"

namespace shearagg {

namespace {

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// Ids leave room for the ids the run hands out later (new aggregates, doubling clones).
constexpr std::int64_t kMaxFileId = std::numeric_limits<std::int64_t>::max() / 4;

// The contact state of one aggregate given as geometry: the DEM's switch
// (ForceField::update_contacts, docs/model.md 4.2) from the listed contacts.
std::vector<Bond> contact_rule_bonds(const Aggregate& a, const std::vector<long>& lines, const contact::ForceField& ff,
                                     const std::string& source) {
  const contact::ContactModel& m = ff.model();
  auto where = [&](int p) { return std::to_string(lines[static_cast<size_t>(p)]); };
  contact::ContactSet set;
  for (const Bond& b : a.bonds) {
    if (set.contains(b.p, b.q))
      fail(ErrorKind::Input, source + ": aggregate " + std::to_string(a.id) + ": the bond of the particles on lines " +
                                 where(b.p) + " and " + where(b.q) + " is listed twice");
    contact::ContactPair c;
    c.a = b.p;
    c.b = b.q;
    c.has_springs = m.springs;
    if (c.has_springs)
      c.spring =
          contact::spring_at_creation((a.x[static_cast<size_t>(b.q)] - a.x[static_cast<size_t>(b.p)]).normalized());
    set.insert(c);
  }
  const contact::StepReport rep = ff.update_contacts(a.x, set);
  if (!rep.broken.empty()) {
    const auto [p, q] = rep.broken.front();
    const double h = (a.x[static_cast<size_t>(q)] - a.x[static_cast<size_t>(p)]).norm() - 2.0;
    fail(ErrorKind::Input, source + ": aggregate " + std::to_string(a.id) + ": the bond of the particles on lines " +
                               where(p) + " and " + where(q) + " is no JKR contact: gap " + num(h) +
                               " a > pull-off gap h_po = " + num(m.h_po) + " a (E12)");
  }
  std::vector<Bond> bonds;
  for (const contact::ContactPair& c : set.pairs()) bonds.push_back(contact::bond_from_contact(c, c.a, c.b));
  return bonds;
}

// The first particle that the bonds do not connect to particle 0, or -1.
int unconnected_particle(const Aggregate& a) {
  std::vector<int> parent(static_cast<size_t>(a.size()));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int p) {
    while (parent[static_cast<size_t>(p)] != p) p = parent[static_cast<size_t>(p)];
    return p;
  };
  for (const Bond& b : a.bonds) parent[static_cast<size_t>(root(b.p))] = root(b.q);
  for (int p = 1; p < a.size(); ++p)
    if (root(p) != root(0)) return p;
  return -1;
}

const Aggregate* find_aggregate(const Population& pop, std::int64_t id) {
  for (const auto& a : pop.aggregates)
    if (a.id == id) return &a;
  return nullptr;
}

}  // namespace

Population population_from_text(const RunConfig& cfg, const std::string& text, const std::string& source,
                                const std::string& config_path) {
  morphology::TextImportOptions opt;
  opt.radius_m = cfg.system.radius;
  // The overlap bound of the import made the DEM's: 2a(1 - max_overlap) = (2 + min_gap) a.
  const dem::ResultBounds bounds = dem::ResultBounds::from_config(cfg);
  opt.geometry.max_overlap = -bounds.min_gap / 2.0;
  morphology::TextImport in;
  try {
    in = morphology::parse_aggregate_text(text, source, opt);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Mismatch) throw;
    fail(ErrorKind::Mismatch, std::string(e.what()) + " (system.radius of " + config_path + ")");
  }
  std::int64_t n_particles = 0, max_id = -1;
  for (size_t k = 0; k < in.aggregates.size(); ++k) {
    const Aggregate& a = in.aggregates[k];
    if (a.id < 0 || a.id > kMaxFileId)
      fail(ErrorKind::Input, source + ":" + std::to_string(in.lines[k].front()) + ": aggregate id " +
                                 std::to_string(a.id) + " must be in 0.." + std::to_string(kMaxFileId));
    n_particles += a.size();
    max_id = std::max(max_id, a.id);
  }
  if (n_particles != cfg.system.n0)
    fail(ErrorKind::Mismatch, config_path + ": system.n0 = " + std::to_string(cfg.system.n0) + ", but " + source +
                                  " has " + std::to_string(n_particles) +
                                  " primary particles (a snapshot built from aggregates has N0 = their number of "
                                  "primary particles: set system.n0 = " +
                                  std::to_string(n_particles) + ")");
  const contact::ForceField ff(contact::make_model(contact::params_from_config(cfg), cfg.units()));
  Population pop = mc::initial_population(cfg);  // scales, DeltaV, seed, labels as for N0 monomers
  pop.aggregates.clear();
  for (size_t k = 0; k < in.aggregates.size(); ++k) {
    Aggregate a = std::move(in.aggregates[k]);
    if (!in.bonds_from_file) a.bonds.clear();  // the import's distance criterion is not the contact rule
    translate(a, -centre_of_mass(a));
    a.bonds = contact_rule_bonds(a, in.lines[k], ff, source);
    if (const int p = unconnected_particle(a); p >= 0)
      fail(ErrorKind::Input, source + ":" + std::to_string(in.lines[k][static_cast<size_t>(p)]) + ": aggregate " +
                                 std::to_string(a.id) + ": this particle is not connected to the one on line " +
                                 std::to_string(in.lines[k].front()) +
                                 " by contacts (the contact rule bonds pairs with gap <= 0, docs/model.md 4.2; a "
                                 "listed bond is kept up to the pull-off gap h_po)");
    pop.aggregates.push_back(std::move(a));
  }
  pop.next_id = max_id + 1;
  pop.history.clear();
  pop.history.push_back(mc::history_row(pop, -1, "initial"));
  SHEARAGG_CHECK(pop.total_particles() == pop.n0, "snapshot from aggregates: N_p != N0");
  return pop;
}

Population read_population_text(const RunConfig& cfg, const std::string& path, const std::string& config_path) {
  return population_from_text(cfg, read_text_file(path), path, config_path);
}

Event hand_made_event(const Population& pop, const RunConfig& cfg, std::int64_t id_i, std::int64_t id_j,
                      const Vec3& offset, const std::string& snapshot_path) {
  if (id_i == id_j) fail(ErrorKind::Usage, "--pair: the two ids must differ (got " + std::to_string(id_i) + " twice)");
  const Aggregate* ai = find_aggregate(pop, id_i);
  const Aggregate* aj = find_aggregate(pop, id_j);
  for (const auto& [id, a] : {std::pair{id_i, ai}, std::pair{id_j, aj}})
    if (!a) fail(ErrorKind::Usage, "--pair: aggregate " + std::to_string(id) + " is not in " + snapshot_path);
  if (!offset.allFinite()) fail(ErrorKind::Usage, "--offset: the three components must be finite (metres)");
  Event e = mc::schedule_event(pop, cfg);  // E3-E4 from the stream (seed, next_event), digests
  e.id_i = id_i;
  e.id_j = id_j;
  e.size_i = ai->size();
  e.size_j = aj->size();
  e.radius_i = outer_radius(*ai);  // E1
  e.radius_j = outer_radius(*aj);
  e.eps = mc::Kernel::from_config(cfg).eps(e.size_i, e.size_j);  // E2
  const double R_ij = e.radius_i + e.radius_j;
  if (!(offset.norm() > R_ij))
    fail(ErrorKind::Usage, "--offset: |offset| = " + num(offset.norm() * pop.units.length) +
                               " m puts j's centre of mass within R_i + R_j = " + num(R_ij * pop.units.length) +
                               " m (E1) of i's: the two aggregates could overlap at the start");
  e.offset = offset;
  return e;
}

}  // namespace shearagg
