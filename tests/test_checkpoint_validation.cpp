// validate_state: a state built by the neighbour list passes; each damage of the issue (bad CSR
// offsets, contact indices, shifts, NaN, radius, mass, cell, velocities) is an InputError naming
// the dataset, the index and the value.
#include "src/checkpoint_validation.hpp"
#include "src/input_error.hpp"
#include "src/integrator.hpp"
#include "src/neighbor_list.hpp"

#include <cmath>
#include <functional>
#include <gtest/gtest.h>
#include <limits>
#include <string>

namespace granwave {
namespace {

// Four spheres of radius 1 m in a 10 m cube, two pairs within reach, the neighbour list built
// as a run builds it.
State valid_state() {
  State s;
  s.cell.h = 10.0 * Mat3::Identity();
  Particles& p = s.particles;
  // Pairs (0, 1) at |d| = 1.9 m and (2, 3) at 2.1 m: both within 2 R + skin = 2.2 m.
  const Vec3 x[] = {{1, 1, 1}, {2.9, 1, 1}, {5, 5, 5}, {5, 5, 7.1}};
  for (const Vec3& v : x) {
    p.spheres.push_back({v, 1.0, {0.1, 0, 0}, {0, 0, 1}, Vec3::Zero(), Vec3::Zero()});
    p.mass.push_back(2.0);
    p.inertia.push_back(0.8);
    p.motion.push_back(Motion::free);
    p.id.push_back(static_cast<std::int32_t>(p.id.size()));
  }
  s.neighbors.skin = 0.2;
  rebuild(s.neighbors, s.particles, s.cell, s.contacts);
  return s;
}

// Expects validate_state to throw an InputError whose message names the source and contains
// every fragment.
void expect_rejected(const std::function<void(State&)>& damage,
                     const std::vector<std::string>& fragments) {
  State s = valid_state();
  damage(s);
  try {
    validate_state(s, "checkpoint 'x.h5'");
    ADD_FAILURE() << "accepted; expected " << fragments.front();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("checkpoint 'x.h5': ", 0), 0u) << msg;
    for (const std::string& f : fragments)
      EXPECT_NE(msg.find(f), std::string::npos) << f << " | " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(CheckpointValidation, BuiltStatePasses) {
  const State s = valid_state();
  ASSERT_EQ(s.contacts.size(), 2u); // the test below damages real entries
  EXPECT_NO_THROW(validate_state(s, "checkpoint 'x.h5'"));
}

TEST(CheckpointValidation, GatherIndexDamageIsCaught) {
  expect_rejected([](State& s) { s.neighbors.offset[2] = 1000; },
                  {"/neighbors/offset", "index 2", "1000"});
  expect_rejected([](State& s) { s.neighbors.offset[1] = -5; }, {"/neighbors/offset", "-5"});
  expect_rejected([](State& s) { std::swap(s.neighbors.offset[1], s.neighbors.offset[3]); },
                  {"/neighbors/offset", "must not decrease"});
  expect_rejected([](State& s) { s.neighbors.offset.pop_back(); },
                  {"/neighbors/offset", "length 4"});
  expect_rejected([](State& s) { s.neighbors.contact_of[0] = 99; },
                  {"/neighbors/contact_of", "index 0", "99"});
  expect_rejected([](State& s) { s.neighbors.contact_of[0] = -1; },
                  {"/neighbors/contact_of", "-1"});
  expect_rejected(
      [](State& s) { std::swap(s.neighbors.contact_of[0], s.neighbors.contact_of.back()); },
      {"/neighbors/contact_of", "names particle"});
  expect_rejected([](State& s) { s.neighbors.contact_of.push_back(0); },
                  {"/neighbors/contact_of", "length 5"});
}

TEST(CheckpointValidation, ContactKeysAndShiftsAreCaught) {
  expect_rejected([](State& s) { s.contacts.i[0] = -3; }, {"/contacts/i", "index 0", "-3"});
  expect_rejected([](State& s) { s.contacts.j[1] = 4; }, {"/contacts/j", "index 1", "4"});
  expect_rejected([](State& s) { std::swap(s.contacts.i[0], s.contacts.j[0]); },
                  {"/contacts/j", "i = 1 <= j"});
  expect_rejected([](State& s) { s.contacts.shift[0] = ImageShift(0, 30000, 0); },
                  {"/contacts/shift", "30000"});
  expect_rejected([](State& s) { s.contacts.j[0] = s.contacts.i[0]; },
                  {"/contacts/shift", "non-zero image shift"});
  expect_rejected([](State& s) { s.contacts.overlap.pop_back(); },
                  {"/contacts/overlap", "length 1", "expected 2"});
}

TEST(CheckpointValidation, IdsMustBeAPermutation) {
  expect_rejected([](State& s) { s.particles.id[2] = 0; }, {"/particles/id", "index 2", "0"});
  expect_rejected([](State& s) { s.particles.id[1] = 4; }, {"/particles/id", "index 1", "4"});
  expect_rejected([](State& s) { s.particles.id.pop_back(); }, {"/particles/id", "length 3"});
}

TEST(CheckpointValidation, NonFiniteAndUnphysicalValuesAreCaught) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_rejected([&](State& s) { s.particles.position[2][1] = nan; },
                  {"/particles/position", "index 2", "nan"});
  expect_rejected([&](State& s) { s.particles.force[1][0] = inf; },
                  {"/particles/force", "index 1", "inf"});
  expect_rejected([](State& s) { s.particles.radius[3] = -1.0; },
                  {"/particles/radius", "index 3", "-1 m", "> 0"});
  expect_rejected([](State& s) { s.particles.mass[0] = 0.0; },
                  {"/particles/mass", "index 0", "0 kg"});
  expect_rejected([](State& s) { s.particles.velocity[1] = Vec3(1e200, 0, 0); },
                  {"/particles/velocity", "index 1", "1e+200 m/s", "physical limit"});
  expect_rejected([](State& s) { s.particles.angular_velocity[1] = Vec3(0, 0, 1e6); },
                  {"/particles/angular_velocity", "|w| R = 1e+06"});
  expect_rejected([&](State& s) { s.contacts.shear_force.set(0, Vec3(nan, 0, 0)); },
                  {"/contacts/shear_force", "index 0"});
  expect_rejected([&](State& s) { s.contacts.normal_force[1] = inf; },
                  {"/contacts/normal_force", "index 1"});
  expect_rejected([&](State& s) { s.time = nan; }, {"/time"});
  expect_rejected([&](State& s) { s.neighbors.skin = -1.0; }, {"/neighbors/skin"});
  expect_rejected([](State& s) { s.particles.position[0] = Vec3(1e10, 0, 0); },
                  {"/particles/position", "cell lengths"});
}

TEST(CheckpointValidation, CellIsFiniteInvertibleAndWideEnough) {
  expect_rejected([](State& s) { s.cell.h.setZero(); },
                  {"/cell/h", "det h = 0", "positive volume"});
  expect_rejected([](State& s) { s.cell.h(1, 1) = std::numeric_limits<double>::quiet_NaN(); },
                  {"/cell/h", "index 4", "nan"});
  expect_rejected([](State& s) { s.cell.h(2, 2) = -10.0; }, {"/cell/h", "det h = -1000"});
  // 5 times thinner than a diameter: 0.4 m against the largest radius 1 m.
  expect_rejected([](State& s) { s.cell.h(2, 2) = 0.4; },
                  {"/cell/h", "index 2", "perpendicular width 0.4 m"});
}

TEST(CheckpointValidation, ZeroParticlesAreRejected) {
  expect_rejected([](State& s) { s = State{}; }, {"/particles/position", "at least one particle"});
}

// Finite velocities whose kinetic energy overflows: ½ m v² = ½ · 2 · (1e200)² = inf. Before the
// check the guard compared inf > 1000 · inf (false) and let the run go on; a validated
// checkpoint cannot hold such a state, a diverging run can.
TEST(StabilityGuard, SeesAnInfiniteKineticEnergy) {
  State s = valid_state();
  s.particles.velocity[1] = Vec3(1e200, 0, 0);
  ASSERT_TRUE(s.particles.velocity[1].allFinite());
  Physics physics;
  physics.time_step = 1e-9;
  StabilityGuard guard;
  try {
    guard.check(s, physics);
    ADD_FAILURE() << "the guard let an infinite kinetic energy pass";
  } catch (const StabilityError& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite energy (kinetic inf J"), std::string::npos)
        << e.what();
  }
  // The same state at rest passes the energy test (the time step check may not apply here).
  s.particles.velocity[1] = Vec3::Zero();
  StabilityGuard fresh;
  EXPECT_NO_THROW(fresh.check(s, physics));
}

// Both force paths add a particle's contacts in ascending order (forces.cpp): a gather index
// listing them otherwise would make the results depend on the thread count.
TEST(CheckpointValidation, GatherEntriesOutOfOrderAreRejected) {
  State s = valid_state();
  s.particles.position[2] = Vec3(4.8, 1, 1); // now (0, 1) and (1, 2): particle 1 has two entries
  rebuild(s.neighbors, s.particles, s.cell, s.contacts);
  const NeighborList& nl = s.neighbors;
  std::size_t middle = 0; // the sphere with two contacts (wherever an order put it)
  while (middle < 4 && nl.offset[middle + 1] - nl.offset[middle] != 2)
    ++middle;
  ASSERT_LT(middle, 4u);
  EXPECT_NO_THROW(validate_state(s, "checkpoint 'x.h5'"));
  std::swap(s.neighbors.contact_of[nl.offset[middle]],
            s.neighbors.contact_of[nl.offset[middle] + 1]);
  try {
    validate_state(s, "checkpoint 'x.h5'");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("entries must ascend"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace granwave
