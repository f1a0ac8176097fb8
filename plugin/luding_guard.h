/* -*- c++ -*- ----------------------------------------------------------
   The time-step guard's stability limit of one contact mode, shared by
   pair_style luding and fix wall/luding.  See docs/pair_luding.md.
------------------------------------------------------------------------- */

#ifndef LMP_LUDING_GUARD_H
#define LMP_LUDING_GUARD_H

#include "lmptype.h"
#include <mpi.h>

#include <cmath>

namespace LAMMPS_NS {
namespace Luding {

  // a^2 / I of a solid sphere times its mass: I = 2/5 m a^2
  constexpr double A2_OVER_I_TIMES_M = 2.5;

  // Largest stable time step of one mode, a damped oscillator of frequency omega0
  // and damping ratio zeta.  Velocity Verlet as LAMMPS runs it (forces from half-step
  // velocities) is stable for omega0 dt < 2 (sqrt(1 + zeta^2) - zeta).  With
  // spring_update after, the friction springs take their force from the spring
  // before this step's increment (step 3 of the model), a lag that acts as a
  // negative viscosity -k dt: their damping ratio is zeta - omega0 dt / 2, and
  // with none left the spring gains energy at any dt (lagged).
  inline double stable_step(double omega0, double zeta, bool lagged)
  {
    auto stable = [&](double dt) {
      const double z = lagged ? zeta - 0.5 * omega0 * dt : zeta;
      return z >= 0.0 && omega0 * dt < 2.0 * (std::sqrt(1.0 + z * z) - z);
    };
    double lo = 0.0, hi = 2.0 / omega0;    // stable below lo, unstable at hi
    for (int iter = 0; iter < 60; iter++) {
      const double mid = 0.5 * (lo + hi);
      (stable(mid) ? lo : hi) = mid;
    }
    return lo;
  }

  // contact evaluations deeper than a radius, tallied over a run for the warning at its end
  struct DeepOverlaps {
    bigint count = 0;
    double worst = 0.0;    // largest overlap over the radius it is measured against

    void add(bigint n, double ratio)
    {
      count += n;
      if (ratio > worst) worst = ratio;
    }
    // the run's tally summed over the ranks (collective); the next run starts from zero
    DeepOverlaps collect(MPI_Comm world)
    {
      DeepOverlaps total;
      MPI_Allreduce(&count, &total.count, 1, MPI_LMP_BIGINT, MPI_SUM, world);
      MPI_Allreduce(&worst, &total.worst, 1, MPI_DOUBLE, MPI_MAX, world);
      *this = DeepOverlaps();
      return total;
    }
  };

}    // namespace Luding
}    // namespace LAMMPS_NS

#endif
