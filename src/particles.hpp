// Particle state (SCIENCE §3): the six fields the force sweep reads and writes for every contact
// in one record per sphere, the others one contiguous array each.
#pragma once

#include "vec.hpp"

#include <algorithm>
#include <compare>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace granwave {

// How a particle moves: integrated from its forces, or held on a prescribed velocity.
enum class Motion : std::uint8_t {
  free = 0,      // Newton's equations
  kinematic = 1, // velocity and angular velocity prescribed (held when both are zero)
};

// What a contact reads of its two spheres (x, R, v, ω) and adds to them (F, τ): two cache lines
// per sphere. Beyond the L3 a contact's far sphere costs two line fills where six arrays cost six
// (with the fused step's skipped list check, 1.08–1.11× faster at 1,024,000 spheres and the same
// at 16,000; docs/results.md, "One record per sphere").
struct alignas(64) SphereRecord {
  Vec3 position;         // x [m], Cartesian, not necessarily wrapped into the cell
  double radius;         // R [m]
  Vec3 velocity;         // v [m/s], fluctuation about the affine field L x
  Vec3 angular_velocity; // ω [rad/s]
  Vec3 force;            // F [N], contact force sum of the last force evaluation
  Vec3 torque;           // τ [N·m]
};
static_assert(sizeof(SphereRecord) == 128, "two cache lines per sphere");

// The doubles of a record, for the loops that run over raw doubles (integrator.cpp): sphere k's
// field starts at record_doubles·k + its offset.
constexpr std::ptrdiff_t record_doubles = 16;
constexpr std::ptrdiff_t position_at = 0, radius_at = 3, velocity_at = 4, angular_velocity_at = 7,
                         force_at = 10, torque_at = 13;

// One field of every record, read and written like an array of it: f[k], begin()/end() (random
// access), size(). It belongs to its Particles (Particles' copies rebind it) and never changes
// the number of records: assigning values of another length is a std::length_error.
template <class T, T SphereRecord::*Member> class SphereField {
public:
  template <class Record> class Iterator {
  public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = T;
    using difference_type = std::ptrdiff_t;
    using reference = std::conditional_t<std::is_const_v<Record>, const T&, T&>;
    using pointer = std::conditional_t<std::is_const_v<Record>, const T*, T*>;

    Iterator() = default;
    explicit Iterator(Record* at) : at_(at) {}
    reference operator*() const { return at_->*Member; }
    pointer operator->() const { return &(at_->*Member); }
    reference operator[](difference_type n) const { return at_[n].*Member; }
    Iterator& operator++() { return ++at_, *this; }
    Iterator operator++(int) { return Iterator(at_++); }
    Iterator& operator--() { return --at_, *this; }
    Iterator operator--(int) { return Iterator(at_--); }
    Iterator& operator+=(difference_type n) { return at_ += n, *this; }
    Iterator& operator-=(difference_type n) { return at_ -= n, *this; }
    friend Iterator operator+(Iterator a, difference_type n) { return a += n; }
    friend Iterator operator+(difference_type n, Iterator a) { return a += n; }
    friend Iterator operator-(Iterator a, difference_type n) { return a -= n; }
    friend difference_type operator-(const Iterator& a, const Iterator& b) { return a.at_ - b.at_; }
    auto operator<=>(const Iterator&) const = default;

  private:
    Record* at_ = nullptr;
  };
  using iterator = Iterator<SphereRecord>;
  using const_iterator = Iterator<const SphereRecord>;
  using value_type = T;

  explicit SphereField(std::vector<SphereRecord>* records) : records_(records) {}
  SphereField(const SphereField&) = delete;
  SphereField& operator=(const SphereField& other) { return assign(other.begin(), other.end()); }
  SphereField& operator=(const std::vector<T>& values) {
    return assign(values.begin(), values.end());
  }
  SphereField& operator=(std::initializer_list<T> values) {
    return assign(values.begin(), values.end());
  }

  T& operator[](std::size_t k) { return (*records_)[k].*Member; }
  const T& operator[](std::size_t k) const { return (*records_)[k].*Member; }
  std::size_t size() const { return records_->size(); }
  bool empty() const { return records_->empty(); }
  iterator begin() { return iterator(records_->data()); }
  iterator end() { return iterator(records_->data() + records_->size()); }
  const_iterator begin() const { return const_iterator(records_->data()); }
  const_iterator end() const { return const_iterator(records_->data() + records_->size()); }
  std::vector<T> to_vector() const { return std::vector<T>(begin(), end()); }
  bool operator==(const SphereField& other) const {
    return size() == other.size() && std::equal(begin(), end(), other.begin());
  }

private:
  template <class It> SphereField& assign(It first, It last) {
    if (static_cast<std::size_t>(std::distance(first, last)) != size())
      throw std::length_error("a sphere field takes one value per sphere (Particles::resize)");
    std::copy(first, last, begin());
    return *this;
  }

  std::vector<SphereRecord>* records_;
};

// The fields outside the records, one array each.
struct ParticleArrays {
  std::vector<double> mass;    // m [kg]
  std::vector<double> inertia; // I [kg·m²], solid sphere (2/5) m R²
  std::vector<Motion> motion;  // free or kinematic
  // Stable id: the particle's row in the scene's packing, whatever its place in these arrays
  // (a spatial order permutes them, neighbor_list.hpp). Outputs carry it [-].
  std::vector<std::int32_t> id;
};

struct Particles : ParticleArrays {
  std::vector<SphereRecord> spheres; // x, R, v, ω, F, τ of each sphere
  SphereField<Vec3, &SphereRecord::position> position{&spheres};
  SphereField<double, &SphereRecord::radius> radius{&spheres};
  SphereField<Vec3, &SphereRecord::velocity> velocity{&spheres};
  SphereField<Vec3, &SphereRecord::angular_velocity> angular_velocity{&spheres};
  SphereField<Vec3, &SphereRecord::force> force{&spheres};
  SphereField<Vec3, &SphereRecord::torque> torque{&spheres};

  Particles() = default;
  Particles(const Particles& other) : ParticleArrays(other), spheres(other.spheres) {}
  Particles(Particles&& other) noexcept
      : ParticleArrays(std::move(other)), spheres(std::move(other.spheres)) {}
  Particles& operator=(const Particles& other) {
    ParticleArrays::operator=(other);
    spheres = other.spheres;
    return *this;
  }
  Particles& operator=(Particles&& other) noexcept {
    ParticleArrays::operator=(std::move(other));
    spheres = std::move(other.spheres);
    return *this;
  }

  std::size_t size() const { return spheres.size(); }

  // Appends a free solid sphere of density rho [kg/m³] at rest.
  void add_sphere(const Vec3& x, double r, double rho);
  // New entries are zero, free, and get their index as id.
  void resize(std::size_t n);
  // Reorders every array: entry k becomes the old entry new_to_old[k] (a permutation).
  void permute(const std::vector<std::int32_t>& new_to_old);
  // The doubles of the records (record_doubles per sphere).
  double* sphere_doubles() { return spheres.empty() ? nullptr : spheres.front().position.data(); }
};

} // namespace granwave
