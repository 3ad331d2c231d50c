// The benchmark packing of `granwave bench` and the kernel benchmark: made once, cached on disk.
#pragma once

#include "src/build_state.hpp"

#include <filesystem>
#include <iosfwd>

namespace granwave::app {

// The bench scene: 2,000 spheres, radii 20–40 µm, E 70 GPa, ν 0.2, ρ 2500 kg/m³, friction
// angle atan(0.4), k_m = k_tw = 5e-6 N·m/rad, η_m 0.4, Cundall 0.2, compressed to ~5 MPa.
Scene bench_scene();

// The packing replicated `copies` times along each axis (2,000 × copies³ spheres), with
// forces evaluated and the time step set. Reads the cached packing from `cache_dir` or makes it.
Simulation bench_simulation(const std::filesystem::path& cache_dir, int copies, std::ostream& log);

} // namespace granwave::app
