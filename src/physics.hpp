// What acts on a State during a step: contact law, damping, time step and integrator.
#pragma once

#include "contact_law.hpp"

#include <string>

namespace granwave {

enum class IntegratorScheme { velocity_verlet, leapfrog };

struct Physics {
  ContactLawVariant law =
      ContactLaw<HertzNormal, NoTangential, NoRolling, NoTwisting>{{1.0}, {}, {}, {}};
  double damping = 0.0;   // Cundall local damping coefficient λ [-]; 0 selects the undamped loop
  double time_step = 0.0; // Δt [s]
  IntegratorScheme scheme = IntegratorScheme::velocity_verlet;
};

} // namespace granwave
