#include "contact/force_field.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace shearagg::contact {

namespace {

bool pair_less(const ContactPair& p, int a, int b) { return p.a < a || (p.a == a && p.b < b); }

void check_indices(const ContactSet& c, int n) {
  for (const ContactPair& p : c.pairs())
    SHEARAGG_CHECK(p.a >= 0 && p.a < p.b && p.b < n, "contact pair index out of range");
}

void check_sizes(std::size_t a, std::size_t b, const char* what) {
  SHEARAGG_CHECK(a == b, std::string(what) + ": position/rotation arrays differ in size");
}

Vec3 checked_rod(const Vec3& u, const char* name) {
  const double norm = u.norm();
  // Rods are unit vectors; 1e-6 allows for the float round-trip of a stored file only.
  if (!std::isfinite(norm) || std::fabs(norm - 1.0) > 1e-6)
    fail(ErrorKind::Input,
         std::string("bond ") + name + " is not a unit vector (|rod| = " + std::to_string(norm) + ")");
  return u / norm;
}

}  // namespace

// ---------------- ContactSet ----------------

const ContactPair* ContactSet::find(int a, int b) const {
  if (a > b) std::swap(a, b);
  auto it = std::lower_bound(
      pairs_.begin(), pairs_.end(), std::make_pair(a, b),
      [](const ContactPair& p, const std::pair<int, int>& k) { return pair_less(p, k.first, k.second); });
  if (it != pairs_.end() && it->a == a && it->b == b) return &*it;
  return nullptr;
}

ContactPair* ContactSet::find(int a, int b) {
  return const_cast<ContactPair*>(static_cast<const ContactSet*>(this)->find(a, b));
}

ContactPair& ContactSet::insert(ContactPair p) {
  SHEARAGG_CHECK(p.a != p.b, "contact of a particle with itself");
  if (p.a > p.b) {
    std::swap(p.a, p.b);
    std::swap(p.spring.rod_a, p.spring.rod_b);  // phi_ba = phi_ab: d/dt of both is (Omega_b-Omega_a).n_ab
  }
  auto it = std::lower_bound(
      pairs_.begin(), pairs_.end(), std::make_pair(p.a, p.b),
      [](const ContactPair& q, const std::pair<int, int>& k) { return pair_less(q, k.first, k.second); });
  SHEARAGG_CHECK(it == pairs_.end() || it->a != p.a || it->b != p.b, "contact pair inserted twice");
  return *pairs_.insert(it, p);
}

bool ContactSet::erase(int a, int b) {
  const ContactPair* p = find(a, b);
  if (!p) return false;
  pairs_.erase(pairs_.begin() + (p - pairs_.data()));
  return true;
}

// ---------------- Bond conversion ----------------

ContactPair contact_from_bond(const Bond& bond, int offset, const ContactModel& m) {
  if (bond.p == bond.q || bond.p < 0 || bond.q < 0)
    fail(ErrorKind::Input,
         "bond with invalid particle indices " + std::to_string(bond.p) + ", " + std::to_string(bond.q));
  if (bond.has_springs != m.springs)
    fail(ErrorKind::Mismatch, std::string("bond ") + (bond.has_springs ? "has" : "lacks") +
                                  " springs but the contact model is population " + (m.springs ? "B" : "A"));
  ContactPair c;
  c.a = bond.p + offset;
  c.b = bond.q + offset;
  c.has_springs = bond.has_springs;
  if (c.has_springs) {
    c.spring.rod_a = checked_rod(bond.rod_p, "rod_p");
    c.spring.rod_b = checked_rod(bond.rod_q, "rod_q");
    if (!std::isfinite(bond.torsion)) fail(ErrorKind::Input, "bond torsion is not finite");
    c.spring.torsion = bond.torsion;
  }
  if (c.a > c.b) {
    std::swap(c.a, c.b);
    std::swap(c.spring.rod_a, c.spring.rod_b);
  }
  return c;
}

Bond bond_from_contact(const ContactPair& c, int p_local, int q_local) {
  Bond b;
  b.has_springs = c.has_springs;
  Vec3 rp = c.has_springs ? c.spring.rod_a : Vec3::Zero();
  Vec3 rq = c.has_springs ? c.spring.rod_b : Vec3::Zero();
  if (p_local > q_local) {  // Bond keeps p < q; swapping the ends swaps the rods, phi is symmetric
    std::swap(p_local, q_local);
    std::swap(rp, rq);
  }
  b.p = p_local;
  b.q = q_local;
  b.rod_p = rp;
  b.rod_q = rq;
  b.torsion = c.has_springs ? c.spring.torsion : 0.0;
  return b;
}

void add_bonds(ContactSet& set, const std::vector<Bond>& bonds, int offset, const ContactModel& m) {
  for (const Bond& b : bonds) set.insert(contact_from_bond(b, offset, m));
}

// ---------------- Jacobian ----------------

void Jacobian::reset(int n) {
  n_particles = n;
  central.clear();
  springs.clear();
}

void Jacobian::add_to(Eigen::Ref<Eigen::MatrixXd> M, double scale) const {
  SHEARAGG_CHECK(M.rows() == 6 * n_particles && M.cols() == 6 * n_particles, "Jacobian::add_to: wrong matrix size");
  for (const CentralBlock& c : central) {
    const Mat3 k = scale * c.k;
    M.block<3, 3>(6 * c.a, 6 * c.a) += k;
    M.block<3, 3>(6 * c.b, 6 * c.b) += k;
    M.block<3, 3>(6 * c.a, 6 * c.b) -= k;
    M.block<3, 3>(6 * c.b, 6 * c.a) -= k;
  }
  for (const SpringBlock& s : springs) {
    const int idx[2] = {6 * s.a, 6 * s.b};
    for (int r = 0; r < 2; ++r)
      for (int q = 0; q < 2; ++q) M.block<6, 6>(idx[r], idx[q]) += scale * s.j.block<6, 6>(6 * r, 6 * q);
  }
}

Eigen::MatrixXd Jacobian::dense() const {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6 * n_particles, 6 * n_particles);
  add_to(M);
  return M;
}

void Jacobian::add_triplets(std::vector<Eigen::Triplet<double>>& out, double scale) const {
  out.reserve(out.size() + central.size() * 36 + springs.size() * 144);
  for (const CentralBlock& c : central)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const double v = scale * c.k(i, j);
        out.emplace_back(6 * c.a + i, 6 * c.a + j, v);
        out.emplace_back(6 * c.b + i, 6 * c.b + j, v);
        out.emplace_back(6 * c.a + i, 6 * c.b + j, -v);
        out.emplace_back(6 * c.b + i, 6 * c.a + j, -v);
      }
  for (const SpringBlock& s : springs) {
    const int idx[2] = {6 * s.a, 6 * s.b};
    for (int r = 0; r < 12; ++r)
      for (int q = 0; q < 12; ++q) out.emplace_back(idx[r / 6] + r % 6, idx[q / 6] + q % 6, scale * s.j(r, q));
  }
}

namespace {
// y += (block of each bond) [v_a; v_b], scattered back to a and b.
template <class BlockOf>
void add_spring_products(const std::vector<SpringBlock>& springs, const Eigen::VectorXd& v, Eigen::VectorXd& y,
                         BlockOf block_of) {
  for (const SpringBlock& s : springs) {
    Eigen::Matrix<double, 12, 1> w;
    w << v.segment<6>(6 * s.a), v.segment<6>(6 * s.b);
    const Mat12 j = block_of(s);
    const Eigen::Matrix<double, 12, 1> z = j * w;
    y.segment<6>(6 * s.a) += z.head<6>();
    y.segment<6>(6 * s.b) += z.tail<6>();
  }
}
}  // namespace

Eigen::VectorXd Jacobian::apply(const Eigen::VectorXd& v) const {
  SHEARAGG_CHECK(v.size() == 6 * n_particles, "Jacobian::apply: wrong vector size");
  Eigen::VectorXd y = Eigen::VectorXd::Zero(v.size());
  for (const CentralBlock& c : central) {
    const Vec3 dv = c.k * (v.segment<3>(6 * c.b) - v.segment<3>(6 * c.a));
    y.segment<3>(6 * c.b) += dv;
    y.segment<3>(6 * c.a) -= dv;
  }
  add_spring_products(springs, v, y, [](const SpringBlock& s) -> Mat12 { return s.j; });
  return y;
}

Eigen::VectorXd Jacobian::apply_springs_symmetric(const Eigen::VectorXd& v) const {
  SHEARAGG_CHECK(v.size() == 6 * n_particles, "Jacobian::apply_springs_symmetric: wrong vector size");
  Eigen::VectorXd y = Eigen::VectorXd::Zero(v.size());
  add_spring_products(springs, v, y, [](const SpringBlock& s) -> Mat12 { return 0.5 * (s.j + s.j.transpose()); });
  return y;
}

// ---------------- ForceField ----------------

ForceAndSlope ForceField::central_force(double h, bool in_contact) const {
  return in_contact ? jkr_force(m_, h) : vdw_force_cut(m_, h);
}

void ForceField::evaluate(const std::vector<Vec3>& x, const ContactSet& contacts, Eigen::VectorXd& f,
                          Jacobian* jac) const {
  const int n = static_cast<int>(x.size());
  check_indices(contacts, n);
  f.setZero(6 * n);
  if (jac) jac->reset(n);
  const std::vector<ContactPair>& cp = contacts.pairs();
  const std::size_t nc = cp.size();
  std::size_t k = 0;  // walks the sorted contact list in step with the (i, j) loop
  const bool cut = std::isfinite(m_.vdw_cutoff);
  const double r2_cut = cut ? (2.0 + m_.vdw_cutoff) * (2.0 + m_.vdw_cutoff) : 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec3 xi = x[i];
    for (int j = i + 1; j < n; ++j) {
      const bool in_contact = k < nc && cp[k].a == i && cp[k].b == j;
      const Vec3 d = x[j] - xi;
      const double r2 = d.squaredNorm();
      if (!in_contact && cut && r2 > r2_cut) continue;  // beyond the optional vdW cut-off
      const double r = std::sqrt(r2);
      const double inv_r = 1.0 / r;
      const double h = r - 2.0;
      ForceAndSlope fs;
      if (in_contact) {
        fs = jkr_force(m_, h);  // E10-E11 (inverted)
      } else {
        if (!(h + m_.z0 > 0.0)) {
          std::ostringstream os;
          os << "particles " << i << " and " << j << " overlap (gap " << h
             << " a) without being in contact: contact states not updated, or runaway overlap";
          fail(ErrorKind::Numerical, os.str());
        }
        fs = vdw_force(m_, h);  // E9
      }
      const Vec3 nv = d * inv_r;
      const Vec3 fb = fs.force * nv;  // positive = repulsion, on b along n_ab
      f.segment<3>(6 * j) += fb;
      f.segment<3>(6 * i) -= fb;
      if (jac) {
        // d(f n)/dx_b = f' n n^T + (f/r)(I - n n^T)
        CentralBlock blk;
        blk.a = i;
        blk.b = j;
        const Mat3 nn = nv * nv.transpose();
        blk.k = fs.slope * nn + (fs.force * inv_r) * (Mat3::Identity() - nn);
        jac->central.push_back(blk);
      }
      if (in_contact) {
        const ContactPair& c = cp[k];
        if (c.has_springs) {
          const PairLoads l = spring_loads(m_, d, c.spring);  // E13-E15
          f.segment<3>(6 * i) += l.f_a;
          f.segment<3>(6 * i + 3) += l.t_a;
          f.segment<3>(6 * j) += l.f_b;
          f.segment<3>(6 * j + 3) += l.t_b;
          if (jac) jac->springs.push_back({i, j, spring_jacobian(m_, d, c.spring)});
        }
        ++k;
      }
    }
  }
  SHEARAGG_CHECK(k == nc, "contact list not sorted or holds duplicates");
}

void ForceField::advance_springs(const std::vector<Vec3>& x_old, const std::vector<Vec3>& x_new,
                                 const std::vector<Vec3>& theta, ContactSet& contacts) const {
  check_sizes(x_old.size(), x_new.size(), "advance_springs");
  check_sizes(x_old.size(), theta.size(), "advance_springs");
  check_indices(contacts, static_cast<int>(x_old.size()));
  for (ContactPair& c : contacts.pairs()) {
    if (!c.has_springs) continue;
    const Vec3 n0 = (x_old[c.b] - x_old[c.a]).normalized();
    const Vec3 n1 = (x_new[c.b] - x_new[c.a]).normalized();
    Vec3 axis = n0 + n1;
    const double len = axis.norm();
    axis = len > 1e-12 ? Vec3(axis / len) : n1;  // the bond normal over the step (midpoint)
    advance_spring(c.spring, theta[c.a], theta[c.b], axis);
  }
}

StepReport ForceField::update_contacts(const std::vector<Vec3>& x, ContactSet& contacts) const {
  const int n = static_cast<int>(x.size());
  check_indices(contacts, n);
  StepReport rep;
  // Rupture: in contact and h > h_po (docs/model.md 4.2). The bond and its springs are deleted.
  std::vector<ContactPair>& cp = contacts.pairs();
  std::vector<ContactPair> kept;
  kept.reserve(cp.size());
  for (const ContactPair& c : cp) {
    const double h = (x[c.b] - x[c.a]).norm() - 2.0;
    if (h > switch_gap(true))
      rep.broken.emplace_back(c.a, c.b);
    else
      kept.push_back(c);
  }
  // Formation: not in contact and h <= 0 (approach reaches contact).
  std::vector<ContactPair> added;
  std::size_t k = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const bool was = k < kept.size() && kept[k].a == i && kept[k].b == j;
      if (was) {
        ++k;
        continue;
      }
      // A pair that just broke in this call cannot re-form: it has h > h_po > 0.
      const Vec3 d = x[j] - x[i];
      if (d.squaredNorm() <= (2.0 + switch_gap(false)) * (2.0 + switch_gap(false))) {
        ContactPair c;
        c.a = i;
        c.b = j;
        c.has_springs = m_.springs;
        if (c.has_springs) c.spring = spring_at_creation(d.normalized());
        added.push_back(c);
        rep.formed.emplace_back(i, j);
      }
    }
  cp = std::move(kept);
  for (const ContactPair& c : added) contacts.insert(c);
  return rep;
}

void ForceField::apply_yield(const std::vector<Vec3>& x, ContactSet& contacts, StepReport& rep) const {
  check_indices(contacts, static_cast<int>(x.size()));
  for (ContactPair& c : contacts.pairs()) {
    if (!c.has_springs) continue;
    const YieldEvents y = contact::apply_yield(m_, x[c.b] - x[c.a], c.spring);
    rep.yielded_tangential += int(y.rod_a) + int(y.rod_b);
    rep.yielded_torsion += int(y.torsion);
  }
}

StepReport ForceField::advance(const std::vector<Vec3>& x_old, const std::vector<Vec3>& x_new,
                               const std::vector<Vec3>& theta, ContactSet& contacts) const {
  advance_springs(x_old, x_new, theta, contacts);
  StepReport rep = update_contacts(x_new, contacts);
  apply_yield(x_new, contacts, rep);
  return rep;
}

}  // namespace shearagg::contact
