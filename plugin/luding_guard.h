/* -*- c++ -*- ----------------------------------------------------------
   The time-step guard of Luding's contact law, one for pair_style luding and
   fix wall/luding: each contact mode of each type pair (or type and wall) is a
   damped oscillator; the guard stops a run whose step makes one unstable and
   names the ways out.  See docs/pair_luding.rst.
------------------------------------------------------------------------- */

#ifndef LMP_LUDING_GUARD_H
#define LMP_LUDING_GUARD_H

#include "luding_contact.h"

#include <cmath>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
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

  // the guard's name for the adhesive branch, checked like a mode (not a Mode bit of the kernel):
  // f = -kc delta pulls harder the deeper the contact, a growth rate sqrt(kc / m) that the step
  // must resolve as it resolves the k2 oscillation
  constexpr int ADHESIVE = 8;

  // one contact mode as a damped oscillator
  struct Oscillator {
    int mode;             // 0 (normal), ADHESIVE, SLIDE, ROLL or TWIST
    std::string where;    // whose contact: "types 1 2", "type 1 against the wall"
    double omega0, zeta;  // undamped frequency and damping ratio
    double inv_mass;      // of the mode's effective mass
  };

  // the inverse effective masses of a contact's modes
  struct ModeMasses {
    double normal, sliding, rolling;    // rolling and torsion share theirs
  };
  // two spheres of reduced mass m12: sliding takes the rolling of both (1/m12 + a^2/I),
  // rolling and torsion I a^-2 = 2/5 m12
  inline ModeMasses sphere_masses(double inv_m12)
  {
    return {inv_m12, (1.0 + A2_OVER_I_TIMES_M) * inv_m12, A2_OVER_I_TIMES_M * inv_m12};
  }
  // a sphere of mass m against a wall (infinite mass; the lever a'_ij = 2a': (a'_ij/a)^2 a^2/I)
  inline ModeMasses wall_masses(double inv_m)
  {
    return {inv_m, (1.0 + A2_OVER_I_TIMES_M) * inv_m, 4.0 * A2_OVER_I_TIMES_M * inv_m};
  }

  // append the oscillators of one contact (its coefficients and blocks) on these masses
  void add_oscillators(const Coeffs &c, int modes, const ModeMasses &m, const std::string &where,
                       std::vector<Oscillator> &out);

  // shortest duration of a normal contact among the oscillators (infinite: none underdamped)
  double contact_time(const std::vector<Oscillator> &modes);

  // who checks, for its messages
  struct GuardStyle {
    std::string name;           // "Pair luding"
    std::string spring_before;  // the command that removes the spring lag
    std::string guard_warn;     // the command that runs anyway
    std::string deep;           // what went too deep ("contact evaluations ... the smaller radius")
    std::string deep_remedy;    // and what to do about it
  };

  // The guard: with an unstable mode a run that integrates stops (guard_stops) with the
  // remedies of the worst mode; otherwise an unstable, large or overdamped step and the
  // spring lag are warned about, each finding once (last_message remembers them).
  // Call on every rank; rank 0 prints.
  void check_timestep(LAMMPS *lmp, const GuardStyle &who, const std::vector<Oscillator> &modes,
                      double dt, bool spring_first, bool guard_stops, std::string &last_message);

}    // namespace Luding
}    // namespace LAMMPS_NS

#endif
