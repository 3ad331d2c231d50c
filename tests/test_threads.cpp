// Results are bit-identical for any OpenMP thread count, on a system large enough that every
// parallel loop of the step really runs in parallel (above parallel_threshold).
#include "src/integrator.hpp"
#include "src/neighbor_list.hpp"
#include "src/packing.hpp"
#include "src/parallel.hpp"
#include "tests/compressed_packing.hpp"

#include <algorithm>
#include <cstdlib>
#include <gtest/gtest.h>
#include <numeric>
#include <omp.h>
#include <random>

namespace granwave {
namespace {

using Compressed = CompressedPacking;

TEST(Threads, StepIsBitIdenticalForOneAndTwoThreads) {
  const Compressed packing = compressed_packing();
  const State& start = packing.state;
  const Physics& ph = packing.physics;

  const int threads = omp_get_max_threads();
  State one = start;
  State two = start;
  // Every step on the requested count (the tuner would pick its own).
  one.thread_tuner.adaptive = false;
  two.thread_tuner.adaptive = false;
  omp_set_num_threads(1);
  for (int k = 0; k < 400; ++k)
    advance(one, ph);
  omp_set_num_threads(2);
  for (int k = 0; k < 400; ++k)
    advance(two, ph);
  // The default: the tuner switches between one thread and the team of two by timing; the
  // results must not see it.
  State tuned = start;
  tuned.thread_tuner.adaptive = true; // on even under ctest's OMP_NUM_THREADS=1
  for (int k = 0; k < 400; ++k)
    advance(tuned, ph);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.particles.position, tuned.particles.position);
  EXPECT_EQ(one.particles.angular_velocity, tuned.particles.angular_velocity);
  EXPECT_EQ(one.contacts.shear_force, tuned.contacts.shear_force);
  EXPECT_EQ(tuned.thread_tuner.steps_single + tuned.thread_tuner.steps_team, 400);

  ASSERT_GE(one.contacts.size(), static_cast<std::size_t>(parallel_threshold));
  ASSERT_GE(one.particles.size(), static_cast<std::size_t>(parallel_threshold));
  long touching = 0;
  for (std::size_t c = 0; c < one.contacts.size(); ++c)
    touching += one.contacts.overlap[c] > 0.0;
  EXPECT_GT(touching, 100);
  EXPECT_EQ(one.particles.position, two.particles.position);
  EXPECT_EQ(one.particles.velocity, two.particles.velocity);
  EXPECT_EQ(one.particles.angular_velocity, two.particles.angular_velocity);
  EXPECT_EQ(one.particles.force, two.particles.force);
  EXPECT_EQ(one.particles.torque, two.particles.torque);
  EXPECT_EQ(one.contacts.shear_force, two.contacts.shear_force);
  EXPECT_EQ(one.contacts.rolling_moment, two.contacts.rolling_moment);
  EXPECT_EQ(one.cell.h, two.cell.h);
  EXPECT_EQ(one.boundary_work, two.boundary_work);
  EXPECT_EQ(two.thread_tuner.steps_team, 400); // the team really ran
}

// The tuner's trials cost a bounded share of a long run, whatever a step costs: driven with
// made-up step times (one thread s, the team t), the run's summed time stays within 4 % of all
// steps at the faster count. The run after a trial lasts at least 30 times the trial, so its
// one-thread steps cost at most (s − t) / (30 (s + t)) of it: under 2 % here, 4 % leaves room for
// the first trial and the run's last cycle. With runs of a fixed second, the 1,024,000-sphere
// times (0.1 s and 0.06 s a step) gave 6.4 %.
TEST(ThreadTuner, TrialsTakeABoundedShareOfALongRun) {
  struct Case {
    double single, team; // s a step
    std::int64_t steps;
  };
  for (const Case& k : {Case{0.1, 0.06, 20000}, Case{1e-4, 6e-5, 2000000}, Case{0.1, 0.15, 20000},
                        Case{0.02, 0.012, 50000}}) {
    ThreadTuner tuner;
    tuner.adaptive = true;
    tuner.consult_load = false;
    double simulated = 0.0; // the made-up step times summed [s], not a measured time
    for (std::int64_t n = 0; n < k.steps; ++n) {
      const double seconds = tuner.begin_step(2, 100000) > 1 ? k.team : k.single;
      simulated += seconds;
      tuner.record_step(false, seconds);
    }
    const double best = static_cast<double>(k.steps) * std::min(k.single, k.team);
    EXPECT_LE(simulated, 1.04 * best) << "one thread " << k.single << " s, team " << k.team << " s";
    EXPECT_EQ(tuner.steps_single + tuner.steps_team, k.steps);
    if (k.team < k.single)
      EXPECT_GT(tuner.steps_team, 20 * tuner.steps_single);
    else
      EXPECT_GT(tuner.steps_single, 20 * tuner.steps_team);
  }
}

// Any split of the update after the sweep gives the same bits: the team's update shares fixed
// far from the sweep's ranges (the clamp's limits, half a range either way), on two and three
// threads, against one thread, over fused steps (advance_steps: the update runs in the sweep's
// parallel region).
TEST(Threads, StepIsBitIdenticalForAnyUpdateSplit) {
  const Compressed packing = compressed_packing();
  const int threads = omp_get_max_threads();
  State one = packing.state;
  one.thread_tuner.adaptive = false;
  omp_set_num_threads(1);
  for (int k = 0; k < 4; ++k) // the fused update runs inside advance_steps
    advance_steps(one, packing.physics, 25);
  struct Split {
    int threads;
    std::vector<double> shifts; // per boundary 1, 2, …: spheres moved to the later thread
  };
  for (const Split& split : {Split{2, {1e9}}, Split{2, {-1e9}}, Split{3, {1e9, -1e9}},
                             Split{3, {-1e9, 1e9}}, Split{3, {25.0, 40.0}}}) {
    State team = packing.state;
    team.thread_tuner.adaptive = false;
    for (std::size_t t = 0; t < split.shifts.size(); ++t)
      team.update_balance.set_shift(split.threads, static_cast<int>(t) + 1, split.shifts[t]);
    omp_set_num_threads(split.threads);
    for (int k = 0; k < 4; ++k)
      advance_steps(team, packing.physics, 25);
    EXPECT_EQ(one.particles.position, team.particles.position) << split.threads;
    EXPECT_EQ(one.particles.velocity, team.particles.velocity) << split.threads;
    EXPECT_EQ(one.particles.angular_velocity, team.particles.angular_velocity) << split.threads;
    EXPECT_EQ(one.contacts.shear_force, team.contacts.shear_force) << split.threads;
  }
  omp_set_num_threads(threads);
}

// The update split follows the threads' finishing times. Driven with made-up times (a model,
// not a measurement): both threads leave the barrier together and thread t's update costs
// c_t per sphere of its share, 11.5 and 8.7 ns (thread 0's and 1's at 16,000 spheres on this
// machine). The split settles where c_0 n_0 = c_1 n_1; it stays within half of either range;
// and with a fixed, larger gap it moves at most 1/64 of the smaller range per step.
TEST(UpdateBalance, SettlesWhereTheThreadsFinishTogether) {
  const std::vector<std::ptrdiff_t> first = {0, 8455, 16000};
  const double cost[2] = {11.5e-9, 8.7e-9}; // s per sphere
  UpdateBalance balance;
  std::ptrdiff_t previous = balance.share_begin(1, first);
  EXPECT_EQ(previous, 8455); // no timings yet: the sweep's ranges
  for (int step = 0; step < 200; ++step) {
    const std::ptrdiff_t split = balance.share_begin(1, first);
    EXPECT_LE(std::abs(split - previous), 7545 / 64 + 2) << step; // the smaller range / 64
    previous = split;
    const double update[2] = {cost[0] * static_cast<double>(split),
                              cost[1] * static_cast<double>(16000 - split)};
    balance.record(update, update, first); // finish = barrier (0) + update
  }
  const double settled = 16000.0 * cost[1] / (cost[0] + cost[1]); // c_0 n_0 = c_1 n_1
  EXPECT_NEAR(static_cast<double>(balance.share_begin(1, first)), settled, 0.01 * settled);
  EXPECT_EQ(balance.share_begin(0, first), 0);
  EXPECT_EQ(balance.share_begin(2, first), 16000);

  // Thread 0 always far later: the split stops at half of its range.
  for (int step = 0; step < 1000; ++step) {
    const double finish[2] = {1.0, 0.0}, update[2] = {1e-4, 1e-4};
    balance.record(finish, update, first);
  }
  EXPECT_EQ(balance.share_begin(1, first), 8455 - 4227);
}

// The force sums do not rely on the list being sorted by j (a bonded list is as given): on a
// list in random order, one, two and three threads give the same bits, and every sphere gets each
// of its contacts once, in its gather index's order (the reference adds ContactList::force and
// torque_on of the stored fields in that order: what both paths must have added).
TEST(Threads, ForceSumsOnAListInRandomOrder) {
  Compressed packing = compressed_packing();
  State& s = packing.state;
  for (int k = 0; k < 50; ++k)
    advance(s, packing.physics); // histories build up
  const ContactList sorted = s.contacts;
  std::vector<std::size_t> order(sorted.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(7));
  ContactList shuffled;
  for (const std::size_t c : order) {
    shuffled.push_back_key(sorted.i[c], sorted.j[c], sorted.shift[c].cast<int>());
    shuffled.copy_state(shuffled.size() - 1, sorted, c);
  }
  s.contacts = shuffled;
  rebuild_gather_index(s.neighbors, s.particles.size(), s.contacts);
  ASSERT_FALSE(s.neighbors.sorted_by_j); // the team sets a flag per sphere of this list
  // Spheres 3 % larger: most listed pairs touch, so a sphere's sum has many non-zero terms and
  // adding them in another order would change its bits.
  for (std::size_t k = 0; k < s.particles.size(); ++k)
    s.particles.radius[k] *= 1.03;
  ASSERT_GE(s.contacts.size(), static_cast<std::size_t>(parallel_threshold));

  // Three threads as well: a sphere of the first share then gets deferred contributions from
  // two later shares, which must come in thread order.
  const int threads = omp_get_max_threads();
  State one = s, two = s, three = s;
  omp_set_num_threads(1);
  compute_forces(one, packing.physics);
  omp_set_num_threads(2);
  compute_forces(two, packing.physics);
  omp_set_num_threads(3);
  compute_forces(three, packing.physics);
  omp_set_num_threads(threads);
  for (const State* x : {&two, &three}) {
    EXPECT_EQ(one.particles.force, x->particles.force);
    EXPECT_EQ(one.particles.torque, x->particles.torque);
    EXPECT_EQ(one.contacts.shear_force, x->contacts.shear_force);
    EXPECT_EQ(one.contacts.normal, x->contacts.normal);
  }
  for (const State* x : {&one, &two, &three}) {
    const NeighborList& nl = x->neighbors;
    for (std::size_t k = 0; k < x->particles.size(); ++k) {
      Vec3 f = Vec3::Zero(), t = Vec3::Zero();
      for (std::int32_t e = nl.offset[k]; e < nl.offset[k + 1]; ++e) {
        const std::int32_t contact = nl.contact_of[e] >> 1;
        const double side = (nl.contact_of[e] & 1) ? 1.0 : -1.0;
        f += side * x->contacts.force(contact);
        t += x->contacts.torque_on(contact, side, x->particles.radius[k]);
      }
      ASSERT_EQ(x->particles.force[k], f) << k;
      ASSERT_EQ(x->particles.torque[k], t) << k;
    }
  }
}

} // namespace
} // namespace granwave
