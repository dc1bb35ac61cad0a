// Legs and checkpoints of an encounter (DemSettings::leg_duration, dem/encounter_checkpoint.hpp;
// docs/dem.md "Legs and checkpoints"): an encounter stopped after a leg and resumed from
// its checkpoint, written to a file and read back, ends bit for bit as the uninterrupted
// one; a checkpoint of another encounter or a malformed one is refused, naming the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "core/error.hpp"
#include "dem/encounter_checkpoint.hpp"
#include "reference_cases.hpp"

using namespace shearagg;
using namespace shearagg::testing;
namespace fs = std::filesystem;

namespace {

struct Interrupted {};  // thrown by on_leg_end: the stop of a session's end, after a leg

// A three-particle population-B cluster meeting a monomer over its whole E20 duration
// (~112/gammadot: eleven legs of 10/gammadot), captured by the bench offset.
ReferenceCase b_case() { return whole_encounter("checkpoint-3+1-B", "B", 3, 1); }

void expect_same_bonds(const std::vector<Bond>& a, const std::vector<Bond>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].p, b[k].p);
    EXPECT_EQ(a[k].q, b[k].q);
    EXPECT_EQ(a[k].has_springs, b[k].has_springs);
    EXPECT_EQ(a[k].rod_p, b[k].rod_p) << "bond " << k;
    EXPECT_EQ(a[k].rod_q, b[k].rod_q) << "bond " << k;
    EXPECT_EQ(a[k].torsion, b[k].torsion) << "bond " << k;
  }
}

// The encounter uninterrupted, with the state after every leg.
struct Recorded {
  dem::EncounterSystem sys;
  dem::DemReport report;
  std::vector<dem::EncounterCheckpoint> legs;
};
Recorded run_recording_legs(const ReferenceCase& c, const RunConfig& cfg) {
  Recorded r;
  dem::DemSettings s = dem::DemSettings::from_config(cfg);
  s.on_leg_end = [&](const dem::EncounterCheckpoint& ck) { r.legs.push_back(ck); };
  r.sys = make_system(c.xi, c.xj, cfg.springs_enabled());
  r.report = dem::simulate(r.sys, c.duration, cfg, s);
  return r;
}

// simulate() resumed from `ck` must refuse it as another encounter's (Error(Mismatch)).
void expect_refused_as_mismatch(const ReferenceCase& c, const RunConfig& cfg, const dem::EncounterCheckpoint& ck,
                                const char* what) {
  dem::DemSettings sr = dem::DemSettings::from_config(cfg);
  sr.resume_from = &ck;
  auto sys = make_system(c.xi, c.xj, cfg.springs_enabled());
  try {
    dem::simulate(sys, c.duration, cfg, sr);
    ADD_FAILURE() << what << " was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Mismatch) << e.what();
  }
}

std::string scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("shearagg-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d.string();
}

// A population-B configuration, an event and a two-particle bonded state to write as a
// checkpoint file in a scratch folder (the refusal tests below).
struct CheckpointCase {
  RunConfig cfg = dem_config("B");
  dem::DemSettings s = dem::DemSettings::from_config(cfg);
  std::string dir, path;
  Event ev;
  dem::EncounterCheckpoint ck;
  CheckpointCase(const std::string& name, int event_index) : dir(scratch(name)), path(dir + "/ck.json") {
    ev.event_index = event_index;
    ev.digest = "d";
    ck.t = 10;
    ck.h = 1e-3;
    ck.x = {Vec3(0, 0, 0), Vec3(2, 0, 0)};
    ck.bonds = {dem::new_bond(ck.x, 0, 1, true)};
  }
  nlohmann::json identity(const Event& e) const { return dem::checkpoint_identity(e, cfg, s, 100.0); }
  nlohmann::json identity() const { return identity(ev); }
  void write() const { dem::write_checkpoint(path, ck, identity(), cfg.units()); }
};

}  // namespace

TEST(DemCheckpoint, AnEncounterResumedFromACheckpointFileEndsBitForBitAsTheUninterruptedOne) {
  const ReferenceCase c = b_case();
  const RunConfig cfg = dem_config("B");
  // Uninterrupted, recording the state after every leg.
  const dem::DemSettings s = dem::DemSettings::from_config(cfg);
  const Recorded rec = run_recording_legs(c, cfg);
  const auto& legs = rec.legs;
  const auto& ref = rec.sys;
  const dem::DemReport& rr = rec.report;
  ASSERT_EQ(static_cast<int>(legs.size()), static_cast<int>(std::ceil(c.duration / s.leg_duration)) - 1)
      << "one checkpoint at every multiple of leg_duration inside the encounter";
  ASSERT_FALSE(ref.bonds.empty()) << "the case must end with bonds (springs) for the comparison to mean much";

  // Stopped after the fourth leg (the stop throws out of simulate, as a signal would end
  // the process), the checkpoint written to a file and read back.
  const std::string dir = scratch("checkpoint");
  const std::string path = dir + "/ck.json";
  Event ev;  // the identity only needs to be the same on both sides
  ev.event_index = 7;
  ev.digest = "d";
  const nlohmann::json id = dem::checkpoint_identity(ev, cfg, s, c.duration);
  {
    dem::DemSettings si = dem::DemSettings::from_config(cfg);
    int n = 0;
    si.on_leg_end = [&](const dem::EncounterCheckpoint& ck) {
      dem::write_checkpoint(path, ck, id, cfg.units());
      if (++n == 4) throw Interrupted{};
    };
    auto sys = make_system(c.xi, c.xj, true);
    EXPECT_THROW(dem::simulate(sys, c.duration, cfg, si), Interrupted);
  }
  const auto ck = dem::read_checkpoint(path, id, true);
  ASSERT_TRUE(ck.has_value());
  EXPECT_EQ(ck->t, legs[3].t);
  EXPECT_EQ(ck->x, legs[3].x) << "positions read back exactly";
  EXPECT_EQ(ck->report.steps, legs[3].report.steps);

  // Resumed: the same final state, bit for bit, and the same counts.
  dem::DemSettings sr = dem::DemSettings::from_config(cfg);
  sr.resume_from = &*ck;
  auto res = make_system(c.xi, c.xj, true);
  const dem::DemReport rs = dem::simulate(res, c.duration, cfg, sr);
  EXPECT_EQ(res.x, ref.x) << "final positions differ from the uninterrupted run";
  expect_same_bonds(res.bonds, ref.bonds);
  EXPECT_EQ(rs.steps, rr.steps);
  EXPECT_EQ(rs.rejected, rr.rejected);
  EXPECT_EQ(rs.far_field_builds, rr.far_field_builds);
  EXPECT_EQ(rs.contacts_formed, rr.contacts_formed);
  EXPECT_EQ(rs.simulated_time, rr.simulated_time);
  fs::remove_all(dir);
}

TEST(DemCheckpoint, TheComparisonSeesAStateThatIsNotTheLegsEnd) {
  // The resume above is not equal by construction: the same checkpoint with one position
  // moved by 1e-9 a ends elsewhere.
  const ReferenceCase c = b_case();
  const RunConfig cfg = dem_config("B");
  const Recorded rec = run_recording_legs(c, cfg);
  ASSERT_GE(rec.legs.size(), 4u);
  dem::EncounterCheckpoint moved = rec.legs[3];
  moved.x[0].x() += 1e-9;
  dem::DemSettings sr = dem::DemSettings::from_config(cfg);
  sr.resume_from = &moved;
  auto res = make_system(c.xi, c.xj, true);
  dem::simulate(res, c.duration, cfg, sr);
  EXPECT_NE(res.x, rec.sys.x);
}

TEST(DemCheckpoint, PopulationAEncountersRunInOneLeg) {
  // Population A's flexible encounters (below rigid_network_min_particles) are unchanged
  // by the legs: no checkpoint is offered, and the result is the one-leg result.
  const ReferenceCase c = whole_encounter("checkpoint-3+1-A", "A", 3, 1);
  const RunConfig cfg = dem_config("A");
  dem::DemSettings s = dem::DemSettings::from_config(cfg);
  int calls = 0;
  s.on_leg_end = [&](const dem::EncounterCheckpoint&) { ++calls; };
  auto a = make_system(c.xi, c.xj, false);
  dem::simulate(a, c.duration, cfg, s);
  EXPECT_EQ(calls, 0);
  dem::DemSettings one = dem::DemSettings::from_config(cfg);
  one.leg_duration = 0;
  auto b = make_system(c.xi, c.xj, false);
  dem::simulate(b, c.duration, cfg, one);
  EXPECT_EQ(a.x, b.x);
  // A checkpoint of rigid networks is another encounter's for these.
  dem::EncounterCheckpoint ck;
  ck.t = 1.0;
  ck.h = 1e-3;
  ck.x = make_system(c.xi, c.xj, false).x;
  ck.rigid = dem::RigidNetworkState{0.1, 0.0, {}};
  expect_refused_as_mismatch(c, cfg, ck, "a rigid-network checkpoint for a flexible encounter");
}

TEST(DemCheckpoint, ARigidNetworkEncounterResumedAfterAHandOverEndsBitForBit) {
  // Population A's rigid networks end a leg at every multiple of rigid_leg_duration reached
  // while rigid; the checkpoint then holds the hand-over loop's state too (the next
  // window, the start of the rigid part, the last bodies). The A51 aggregate meeting a
  // monomer at y0 = 0.1 R_ij (tests/data/dem/yardstick-long): the rigid description hands
  // over to the flexible integrator for the run-ins of the capture at t = 44.9 and 49.4.
  // Its first 62/gammadot (the full case is 140; 430 s under the sanitizers), the state at
  // the leg's end at 60 through a file, resumed. (The stop itself, an exception out of
  // simulate, is the population-B test's.)
  StoredResult stored = read_stored(std::string(SHEARAGG_TEST_DATA) + "/dem/yardstick-long/hit-A51-monomer-A.json");
  ReferenceCase c = stored.input;
  c.duration = 62.0;
  const RunConfig cfg = dem_config("A");
  const Recorded rec = run_recording_legs(c, cfg);
  ASSERT_TRUE(rec.report.rigid_used);
  ASSERT_EQ(rec.report.rigid_handovers, 2) << "the case must hand over for the loop's state to matter";
  ASSERT_EQ(rec.legs.size(), 3u) << "legs end at 20, 40, 60";
  for (const auto& leg : rec.legs) {
    ASSERT_TRUE(leg.rigid.has_value());
    EXPECT_EQ(leg.t, std::round(leg.t / 20.0) * 20.0) << "legs end at multiples of rigid_leg_duration";
  }
  const dem::EncounterCheckpoint& last = rec.legs[2];
  EXPECT_EQ(last.report.rigid_handovers, 2);
  EXPECT_GT(last.rigid->rigid_since, 49.0) << "the rigid part after the second hand-over";

  const std::string dir = scratch("checkpoint-rigid");
  const std::string path = dir + "/ck.json";
  Event ev;
  ev.event_index = 5;
  ev.digest = "d";
  const dem::DemSettings s = dem::DemSettings::from_config(cfg);
  const nlohmann::json id = dem::checkpoint_identity(ev, cfg, s, c.duration);
  dem::write_checkpoint(path, last, id, cfg.units());
  const auto ck = dem::read_checkpoint(path, id, false);
  ASSERT_TRUE(ck.has_value());
  ASSERT_TRUE(ck->rigid.has_value());
  EXPECT_EQ(ck->x, last.x);
  EXPECT_EQ(ck->h, last.h);
  EXPECT_EQ(ck->rigid->window, last.rigid->window);
  EXPECT_EQ(ck->rigid->rigid_since, last.rigid->rigid_since);
  EXPECT_EQ(ck->rigid->bodies, last.rigid->bodies);
  EXPECT_EQ(ck->report.rigid_flexible_time, last.report.rigid_flexible_time);

  dem::DemSettings sr = dem::DemSettings::from_config(cfg);
  sr.resume_from = &*ck;
  auto res = make_system(c.xi, c.xj, false);
  const dem::DemReport rs = dem::simulate(res, c.duration, cfg, sr);
  EXPECT_EQ(res.x, rec.sys.x) << "final positions differ from the uninterrupted run";
  expect_same_bonds(res.bonds, rec.sys.bonds);
  auto counts = [](const dem::DemReport& r) {
    auto j = r.to_json();
    j.erase("wall_seconds");
    return j.dump();
  };
  EXPECT_EQ(counts(rs), counts(rec.report)) << "every count of the report";

  // A checkpoint without the rigid part (a flexible one) is another encounter's.
  dem::EncounterCheckpoint flex = *ck;
  flex.rigid.reset();
  expect_refused_as_mismatch(c, cfg, flex, "a flexible checkpoint for a rigid-network encounter");
  fs::remove_all(dir);
}

TEST(DemCheckpoint, ACheckpointOfAnotherEncounterOrAMalformedOneIsRefused) {
  CheckpointCase k("checkpoint-bad", 7);
  const RunConfig& cfg = k.cfg;
  const dem::DemSettings& s = k.s;
  const std::string& dir = k.dir;
  const std::string& path = k.path;
  const Event& ev = k.ev;
  dem::EncounterCheckpoint& ck = k.ck;
  EXPECT_FALSE(dem::read_checkpoint(path, k.identity(), true).has_value()) << "no file: nothing to continue from";
  k.write();
  Event other = ev;
  other.event_index = 8;
  try {
    dem::read_checkpoint(path, dem::checkpoint_identity(other, cfg, s, 100.0), true);
    ADD_FAILURE() << "a checkpoint of event 7 was accepted for event 8";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Mismatch);
    EXPECT_NE(std::string(e.what()).find(path + ": identity.event_index is 7"), std::string::npos) << e.what();
  }
  // A field broken by hand: named.
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto pos = text.find("\"torsion\":");
  ASSERT_NE(pos, std::string::npos);
  std::ofstream(path) << text.substr(0, pos) << "\"torsion\":\"x\"" << text.substr(text.find_first_of(",}", pos));
  try {
    dem::read_checkpoint(path, dem::checkpoint_identity(ev, cfg, s, 100.0), true);
    ADD_FAILURE() << "a malformed checkpoint was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find(path + ": bonds[0].torsion: not a number"), std::string::npos) << e.what();
  }
  // Bonds that the contact model would refuse are refused here, naming the field: springs
  // of the other population, a pair given twice.
  dem::write_checkpoint(path, ck, dem::checkpoint_identity(ev, cfg, s, 100.0), cfg.units());
  EXPECT_THROW(
      {
        try {
          dem::read_checkpoint(path, dem::checkpoint_identity(ev, cfg, s, 100.0), false);
        } catch (const Error& e) {
          EXPECT_NE(std::string(e.what()).find(path + ": bonds[0].has_springs"), std::string::npos) << e.what();
          throw;
        }
      },
      Error);
  ck.bonds.push_back(ck.bonds[0]);
  dem::write_checkpoint(path, ck, dem::checkpoint_identity(ev, cfg, s, 100.0), cfg.units());
  EXPECT_THROW(dem::read_checkpoint(path, dem::checkpoint_identity(ev, cfg, s, 100.0), true), Error);
  fs::remove_all(dir);
}

TEST(DemCheckpoint, ARigidNetworkPartIsReadStrictly) {
  // Population A's rigid part (RigidNetworkState and the report's rigid counts): read back
  // exactly; a particle in two bodies, an index outside the checkpoint, an unknown field,
  // a window that is not positive and a rigid part begun after t are refused, naming the
  // field.
  const RunConfig cfg = dem_config("A");
  const dem::DemSettings s = dem::DemSettings::from_config(cfg);
  const std::string dir = scratch("checkpoint-rigid-strict"), path = dir + "/ck.json";
  Event ev;
  ev.event_index = 2;
  ev.digest = "d";
  const auto id = dem::checkpoint_identity(ev, cfg, s, 100.0);
  dem::EncounterCheckpoint ck;
  ck.t = 20;
  ck.h = 0.037;
  ck.x = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, std::sqrt(3.0), 0)};
  ck.bonds = {dem::new_bond(ck.x, 0, 1, false), dem::new_bond(ck.x, 0, 2, false), dem::new_bond(ck.x, 1, 2, false)};
  ck.report.rigid_used = true;
  ck.report.rigid_handovers = 2;
  ck.report.rigid_flexible_time = 3.25;
  ck.report.rigid_handover_reason = "particles 1 and 2 of different clusters within 0.1 a";
  ck.rigid = dem::RigidNetworkState{0.2, 12.5, {{0, 1}, {2}}};
  dem::write_checkpoint(path, ck, id, cfg.units());
  const auto back = dem::read_checkpoint(path, id, false);
  ASSERT_TRUE(back && back->rigid);
  EXPECT_EQ(back->rigid->bodies, ck.rigid->bodies);
  EXPECT_EQ(back->rigid->window, 0.2);
  EXPECT_EQ(back->rigid->rigid_since, 12.5);
  EXPECT_EQ(back->report.rigid_handover_reason, ck.report.rigid_handover_reason);
  EXPECT_EQ(back->report.rigid_flexible_time, 3.25);
  EXPECT_TRUE(back->report.rigid_used);
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"\"bodies\":[[0,1],[1]]", "rigid.bodies[1]: particle 1 is in two bodies"},
      {"\"bodies\":[[0,1],[3]]", "rigid.bodies[1]: not particle indices of the checkpoint"},
      {"\"bodies\":[[0,1],[2]],\"x\":1", "rigid.x: unknown field"},
      {"\"bodies\":[[0,1],[]]", "rigid.bodies[1]: not a non-empty array"},
  };
  const std::string orig = "\"bodies\":[[0,1],[2]]";
  const auto pos = text.find(orig);
  ASSERT_NE(pos, std::string::npos) << text;
  for (const auto& [insert, message] : edits) {
    std::ofstream(path) << text.substr(0, pos) << insert << text.substr(pos + orig.size());
    try {
      dem::read_checkpoint(path, id, false);
      ADD_FAILURE() << "accepted with " << insert;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input) << e.what();
      EXPECT_NE(std::string(e.what()).find(path + ": " + message), std::string::npos) << e.what();
    }
  }
  const auto wpos = text.find("\"window\":0.2");
  ASSERT_NE(wpos, std::string::npos);
  std::ofstream(path) << text.substr(0, wpos) << "\"window\":0" << text.substr(wpos + 12);
  EXPECT_THROW(dem::read_checkpoint(path, id, false), Error);
  const auto spos = text.find("\"rigid_since\":12.5");
  ASSERT_NE(spos, std::string::npos);
  std::ofstream(path) << text.substr(0, spos) << "\"rigid_since\":25.0" << text.substr(spos + 18);
  try {
    dem::read_checkpoint(path, id, false);
    ADD_FAILURE() << "a rigid part that began after the checkpoint's time was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": rigid.rigid_since: later than t"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// As every reader of the project's files (docs/formats.md): a field this build does not
// write, at any level, and a duplicate key are refused, naming the file and the field; a
// key in the identity that this build does not define is another build's encounter (a
// mismatch, which the workflow answers by starting the encounter afresh).
TEST(DemCheckpoint, UnknownFieldsAndDuplicateKeysAreRefused) {
  const CheckpointCase k("checkpoint-strict", 3);
  const std::string& path = k.path;
  const auto identity = k.identity();
  k.write();
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_TRUE(dem::read_checkpoint(path, identity, true).has_value()) << "the unedited file reads";
  struct Edit {
    std::string find, insert, message;
    ErrorKind kind;
  };
  const std::vector<Edit> edits = {
      {"{\"bonds\":", "{\"extra\":1,\"bonds\":", path + ": extra: unknown field", ErrorKind::Input},
      {"\"torsion\":", "\"torsionx\":0,\"torsion\":", path + ": bonds[0].torsionx: unknown field", ErrorKind::Input},
      {"\"steps\":", "\"stepz\":1,\"steps\":", path + ": report.stepz: unknown field", ErrorKind::Input},
      {"\"a_m\":", "\"b_m\":1,\"a_m\":", path + ": units.b_m: unknown field", ErrorKind::Input},
      {"\"t\":", "\"t\":1.0,\"t\":", "duplicate key", ErrorKind::Input},
      {"\"identity\":{", "\"identity\":{\"zz\":1,", path + ": identity.zz is 1", ErrorKind::Mismatch},
      // population A's rigid part on a population-B checkpoint
      {"{\"bonds\":", "{\"rigid\":{},\"bonds\":", path + ": rigid: rigid networks are population A's",
       ErrorKind::Input},
  };
  for (const Edit& e : edits) {
    const auto pos = text.find(e.find);
    ASSERT_NE(pos, std::string::npos) << e.find;
    std::ofstream(path) << text.substr(0, pos) << e.insert << text.substr(pos + e.find.size());
    try {
      dem::read_checkpoint(path, identity, true);
      ADD_FAILURE() << "accepted with " << e.insert;
    } catch (const Error& err) {
      EXPECT_EQ(err.kind(), e.kind) << err.what();
      EXPECT_NE(std::string(err.what()).find(e.message), std::string::npos) << err.what();
      EXPECT_NE(std::string(err.what()).find(path), std::string::npos) << err.what();
    }
  }
  fs::remove_all(k.dir);
}
