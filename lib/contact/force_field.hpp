// Colloidal force field over a set of primary particles (docs/model.md section 4), internal units
// (a = 1, force 6 pi mu a^2 gammadot, torque force*a; core/units.hpp).
//
// Every pair (a, b) is either in JKR contact (it is in the ContactSet, possibly with bond
// springs for population B) or not (it feels van der Waals, E9, also within one aggregate).
//
// Generalized ordering (matches the DEM's generalized velocities [U_0, Omega_0, U_1, ...]):
//   forces  f = [F_0(3), T_0(3), F_1(3), T_1(3), ...]                       (size 6N)
//   Jacobian J = d f / d [x_0(3), theta_0(3), x_1(3), theta_1(3), ...]      (6N x 6N)
// theta_i is an infinitesimal rotation vector of particle i (Omega_i dt). Sign convention of
// the pair forces: positive = repulsion, acting on b along n_ab = (x_b - x_a)/|x_b - x_a|.
//
// How the DEM uses it each step (docs/contact.md "Use from the DEM"):
//   1. evaluate(x, contacts, f, &J)          forces/torques (and J for an implicit step)
//   2. solve for U, Omega; x_new = x + U dt; theta = Omega dt
//   3. advance(x, x_new, theta, contacts)    rods + torsion, hysteresis switches, yield
//   switch_gap() states where contacts form and break (the DEM's event location uses it).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <limits>
#include <utility>
#include <vector>

#include "contact/jkr.hpp"
#include "contact/params.hpp"
#include "contact/springs.hpp"
#include "contact/vdw.hpp"
#include "population/aggregate.hpp"

namespace shearagg::contact {

// Runtime state of one pair in JKR contact (maps 1:1 to shearagg::Bond).
struct ContactPair {
  int a = 0;  // global particle index, a < b
  int b = 0;
  bool has_springs = false;  // population B
  SpringState spring;        // rods u_ab (on a), u_ba (on b), torsion phi_ab
};

// The pairs in contact, kept sorted by (a, b) with a < b.
class ContactSet {
 public:
  const std::vector<ContactPair>& pairs() const { return pairs_; }
  std::vector<ContactPair>& pairs() { return pairs_; }  // do not reorder or change a, b
  std::size_t size() const { return pairs_.size(); }
  bool empty() const { return pairs_.empty(); }
  bool contains(int a, int b) const { return find(a, b) != nullptr; }
  const ContactPair* find(int a, int b) const;
  ContactPair* find(int a, int b);
  // Inserts (normalising to a < b: swaps the rods; phi is symmetric under the swap).
  // Error(Internal) if the pair is already present or a == b.
  ContactPair& insert(ContactPair p);
  bool erase(int a, int b);
  void clear() { pairs_.clear(); }

 private:
  std::vector<ContactPair> pairs_;
};

// Bond (population file, local indices p < q) <-> ContactPair (global indices).
// contact_from_bond: global = local + offset; Error(Mismatch) if the bond's has_springs
// disagrees with the model's population; Error(Input) for a non-finite or non-unit rod.
ContactPair contact_from_bond(const Bond& bond, int offset, const ContactModel& m);
// p_local, q_local: the aggregate-local indices of c.a and c.b (any order).
Bond bond_from_contact(const ContactPair& c, int p_local, int q_local);
void add_bonds(ContactSet& set, const std::vector<Bond>& bonds, int offset, const ContactModel& m);

// Per-pair blocks of the Jacobian (internal units).
struct CentralBlock {  // central force f(h) n between a and b
  int a = 0, b = 0;
  Mat3 k = Mat3::Zero();  // dF_b/dx_b = dF_a/dx_a = k; dF_a/dx_b = dF_b/dx_a = -k
};
struct SpringBlock {  // springs of one bond
  int a = 0, b = 0;
  Mat12 j = Mat12::Zero();  // d[F_a,T_a,F_b,T_b]/d[x_a,theta_a,x_b,theta_b]
};
struct Jacobian {
  int n_particles = 0;
  std::vector<CentralBlock> central;  // every pair with a non-zero central force
  std::vector<SpringBlock> springs;   // every bond with springs
  void reset(int n);
  // M (6N x 6N) += scale * J.  For an implicit Euler step (R - dt J) V = f + ... use scale = -dt.
  void add_to(Eigen::Ref<Eigen::MatrixXd> M, double scale = 1.0) const;
  Eigen::MatrixXd dense() const;
  void add_triplets(std::vector<Eigen::Triplet<double>>& out, double scale = 1.0) const;
  Eigen::VectorXd apply(const Eigen::VectorXd& v) const;  // J v, matrix-free
  // sym(J_springs) v, matrix-free: the spring blocks only, each as 0.5 (j + j^T) (the
  // spring part of sym(J), since a block's transpose lands on the transposed positions).
  Eigen::VectorXd apply_springs_symmetric(const Eigen::VectorXd& v) const;
};

// What advance()/update_contacts() changed.
struct StepReport {
  std::vector<std::pair<int, int>> formed;  // pairs that entered contact (h <= 0 on approach)
  std::vector<std::pair<int, int>> broken;  // pairs whose contact broke (h > h_po)
  int yielded_tangential = 0;               // tangential springs that yielded
  int yielded_torsion = 0;                  // torsional springs that yielded
};

class ForceField {
 public:
  explicit ForceField(const ContactModel& m) : m_(m) {}
  const ContactModel& model() const { return m_; }

  // The central pair force at gap h for the given contact state, with dF/dh:
  // F_JKR (E10-E11, inverted) in contact, F_vdw (E9, with the optional cut-off) otherwise.
  ForceAndSlope central_force(double h, bool in_contact) const;

  // Forces and torques on every particle, f (size 6N, resized), generalized ordering.
  // If jac != nullptr it is filled with the analytic per-pair Jacobian.
  // Error(Numerical) if a pair not in contact has h <= -z0 (state not updated / runaway overlap);
  // Error(Internal) if a contact index is out of range.
  void evaluate(const std::vector<Vec3>& x, const ContactSet& contacts, Eigen::VectorXd& f,
                Jacobian* jac = nullptr) const;

  // One state update after the particles moved from x_old to x_new and turned by theta
  // (rotation vectors Omega dt): advance_springs, then update_contacts at x_new, then
  // apply_yield at x_new.
  StepReport advance(const std::vector<Vec3>& x_old, const std::vector<Vec3>& x_new, const std::vector<Vec3>& theta,
                     ContactSet& contacts) const;
  // Rods rotated by theta (Rodrigues), torsion += (theta_b - theta_a) . n_mid, n_mid the
  // normalised mean of the old and new bond normals (E15).
  void advance_springs(const std::vector<Vec3>& x_old, const std::vector<Vec3>& x_new, const std::vector<Vec3>& theta,
                       ContactSet& contacts) const;
  // Hysteresis (docs/model.md 4.2): contact pairs with h > h_po are deleted (bond and springs);
  // other pairs with h <= 0 enter contact (population B: unstrained springs created).
  StepReport update_contacts(const std::vector<Vec3>& x, ContactSet& contacts) const;
  void apply_yield(const std::vector<Vec3>& x, ContactSet& contacts, StepReport& report) const;

  // The contact switch (docs/model.md 4.2), the one statement of the rule: a pair not in contact
  // enters contact at h <= switch_gap(false) = 0, a pair in contact leaves it at
  // h > switch_gap(true) = h_po. update_contacts() applies it; the DEM's event location
  // (lib/dem/event_location.hpp) stops steps at it.
  double switch_gap(bool in_contact) const { return in_contact ? m_.h_po : 0.0; }

 private:
  ContactModel m_;
};

}  // namespace shearagg::contact
