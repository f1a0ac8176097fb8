/* -*- c++ -*- ----------------------------------------------------------
   Luding's cohesive-frictional contact: the per-contact kernel.

   Shared by pair_style luding and luding/omp.  The model (and every sign
   convention) is the one stated in docs/pair_luding.rst; n points from j to i,
   forces and torques are those acting on i unless named _j.
------------------------------------------------------------------------- */

#ifndef LMP_LUDING_CONTACT_H
#define LMP_LUDING_CONTACT_H

#include <cmath>
#include <type_traits>

// the kernel is large for an inliner's taste, but inlined into its loop it
// keeps the pair's data in registers (12% fewer instructions, callgrind); the
// same holds for the pair loop's per-contact lambda (LUDING_LAMBDA_INLINE:
// without it the Table-2 scene ran 2-4% slower, bench_contact.py --baseline) and
// for its stick/slip and spring rotation, which the kk build left as calls (perf)
#if defined(__GNUC__)
#define LUDING_LAMBDA_INLINE __attribute__((always_inline))
#else
#define LUDING_LAMBDA_INLINE
#endif
// built against a LAMMPS with KOKKOS (the plugin's kk styles) every function of the kernel is
// also a device function: pair_style luding/kk runs this same source on the GPU
#ifdef LUDING_KOKKOS
#include <Kokkos_Macros.hpp>
#define LUDING_FUNCTION KOKKOS_INLINE_FUNCTION
#define LUDING_ALWAYS_INLINE KOKKOS_FORCEINLINE_FUNCTION
#else
#define LUDING_FUNCTION inline
#if defined(__GNUC__)
#define LUDING_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define LUDING_ALWAYS_INLINE inline
#endif
#endif

namespace LAMMPS_NS {
namespace Luding {

  // which optional modes a model has (bit mask)
  enum Mode { SLIDE = 1, ROLL = 2, TWIST = 4 };

  // history slots: delta_max, then the springs of the active modes
  constexpr int history_size(int modes)
  {
    return 1 + ((modes & SLIDE) ? 3 : 0) + ((modes & ROLL) ? 3 : 0) + ((modes & TWIST) ? 1 : 0);
  }
  constexpr int slide_slot(int) { return 1; }
  constexpr int roll_slot(int modes) { return 1 + ((modes & SLIDE) ? 3 : 0); }
  constexpr int twist_slot(int modes) { return roll_slot(modes) + ((modes & ROLL) ? 3 : 0); }

  // one stick/slip mode (sliding, rolling or torsion)
  struct Friction {
    double k = 0.0, gamma = 0.0, mu_s = 0.0, mu_d = 0.0;
  };

  // coefficients of one type pair
  struct Coeffs {
    double k1 = 0.0, k2 = 0.0, kc = 0.0, phi_f = 0.0, gamma_n = 0.0, f0 = 0.0;
    Friction slide, roll, twist;
    // derived: delta*_max = plastic_depth * 2 a12 (infinite when k1 == k2)
    double plastic_depth = 0.0;
    // smallest contact-detection cutoff the user asked for (0: the radii decide)
    double cutoff = 0.0;
  };

  // what a contact evaluation returns besides forces (for single() and tallies)
  struct Report {
    double delta, delta_max, fn, ft, fr, fo, energy;
    int sliding;    // Mode bits of the modes that slipped
  };

  LUDING_FUNCTION double dot3(const double *a, const double *b)
  {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  }

  LUDING_FUNCTION void cross3(const double *a, const double *b, double *c)
  {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  }

  // keep a tangential spring in the tangent plane as the contact turns:
  // project it onto the plane normal to n and restore its length
  LUDING_ALWAYS_INLINE void rotate_into_plane(double *xi, const double *n)
  {
    const double old2 = dot3(xi, xi);
    if (old2 == 0.0) return;
    const double xn = dot3(xi, n);
    for (int d = 0; d < 3; d++) xi[d] -= xn * n[d];
    // the length is restored by sqrt(old2 / new2) = (1 - eps)^(-1/2), eps = xn^2 / old2.
    // A contact turns little in one step: for eps < 1e-5 the series 1 + eps/2 + 3 eps^2/8
    // equals it to round-off and saves a square root per spring (the kernel's slowest chain)
    const double eps = xn * xn / old2;
    double scale;
    if (eps < 1e-5) {
      scale = 1.0 + eps * (0.5 + 0.375 * eps);
    } else {
      const double new2 = dot3(xi, xi);
      scale = (new2 > 0.0) ? std::sqrt(old2 / new2) : 0.0;
    }
    for (int d = 0; d < 3; d++) xi[d] *= scale;
  }

  // the time step and the two readings of the model a user may choose:
  // whether the friction springs take this step's increment before the force
  // (as LAMMPS' granular) or after it (step 3 of the model; a lag that acts as
  // a viscosity -k dt, see the time-step guard), and whether the Coulomb limit
  // takes the net normal force max(0, f_n) or, as Luding 2008, its
  // repulsive part max(0, f_n + kc delta + f0) (adhesion does not reduce friction)
  struct Scheme {
    double dt;
    bool spring_first;
    bool coulomb_net;
  };

  // the one stick/slip routine of the model, for a spring of DIM components:
  // force f from spring xi and relative velocity v under the Coulomb force
  // f_coulomb; advances xi over the time step.  Returns true when the mode slips.
  template <int DIM>
  LUDING_ALWAYS_INLINE bool stick_slip(const Friction &c, double f_coulomb, const double *v, double *xi,
                         double *f, const Scheme &scheme)
  {
    if (scheme.spring_first)
      for (int d = 0; d < DIM; d++) xi[d] += v[d] * scheme.dt;
    double f2 = 0.0;
    for (int d = 0; d < DIM; d++) {
      f[d] = -c.k * xi[d] - c.gamma * v[d];
      f2 += f[d] * f[d];
    }
    const double limit = c.mu_s * f_coulomb;
    if (f2 <= limit * limit) {
      if (!scheme.spring_first)
        for (int d = 0; d < DIM; d++) xi[d] += v[d] * scheme.dt;
      return false;
    }
    // slip: cap the force at the dynamic limit, keep the spring consistent with it
    const double scale = c.mu_d * f_coulomb / std::sqrt(f2);
    for (int d = 0; d < DIM; d++) {
      f[d] *= scale;
      xi[d] = -(f[d] + c.gamma * v[d]) / c.k;
    }
    return true;
  }

  // Elasto-plastic adhesive normal law: returns f_hys, updates delta_max and
  // stores the unloading stiffness k2 (for the energy f_hys^2 / 2 k2).
  LUDING_FUNCTION double hysteretic_force(const Coeffs &c, double delta, double a12, double &delta_max,
                                 double &k2)
  {
    const double delta_star = c.plastic_depth * 2.0 * a12;
    if (delta > delta_max) delta_max = (delta < delta_star) ? delta : delta_star;
    k2 = (delta_max < delta_star) ? c.k1 + (c.k2 - c.k1) * delta_max / delta_star : c.k2;
    // k2 (delta - delta0) with delta0 = (1 - k1/k2) delta_max, without dividing
    double f_hys = k2 * delta - (k2 - c.k1) * delta_max;
    if (f_hys < -c.kc * delta) {
      // on the adhesive branch: move delta_max so that reloading leaves it on a k2 line
      f_hys = -c.kc * delta;
      delta_max = (k2 + c.kc) / (k2 - c.k1) * delta;
    }
    return f_hys;
  }

  // the geometry of one contact in touch: what the law needs of the two bodies' shapes
  struct Touch {
    double n[3];      // unit normal, from j (or the wall) to i
    double delta;     // overlap
    double a12;       // reduced radius, for the plastic depth
    double ai, aj;    // corrected radii a'_i, a'_j: the sliding arms
    double aij;       // rolling and torsion lever a'_ij = 2 a'_i a'_j / (a'_i + a'_j)
  };

  // two spheres, del = x_i - x_j, rsq = |del|^2 < (radi + radj)^2
  LUDING_FUNCTION Touch sphere_touch(const double *del, double rsq, double radi, double radj)
  {
    const double r = std::sqrt(rsq);
    const double rinv = 1.0 / r;
    const double delta = radi + radj - r;
    const double ai = radi - 0.5 * delta, aj = radj - 0.5 * delta;
    return {{del[0] * rinv, del[1] * rinv, del[2] * rinv}, delta, radi * radj / (radi + radj),
            ai, aj, 2.0 * ai * aj * rinv};    // a'_i + a'_j = r
  }

  // a sphere against a wall, the limit of a sphere j of infinite radius and mass:
  // a12 = a_i, a'_ij = 2 a'_i; the wall does not spin, so its arm aj is never used (0).
  // n: unit normal from the wall into the sphere; distance: centre to wall (< radi)
  LUDING_FUNCTION Touch wall_touch(const double *n, double distance, double radi)
  {
    const double delta = radi - distance;
    const double ai = radi - 0.5 * delta;
    return {{n[0], n[1], n[2]}, delta, radi, ai, 0.0, 2.0 * ai};
  }

  // the bodies' velocities at their centres (a wall's: at the contact point)
  struct Motion {
    const double *vi, *vj, *wi, *wj;
  };

  // Forces and torques of one contact in touch.
  // f: force on i (j gets -f); ti, tj: torques on i and j.
  // history holds delta_max and the springs; it is advanced in place.
  // what a caller needs besides forces and torques: nothing (plain steps), the
  // energy (tally steps), or the whole report (single())
  enum Output { FORCES = 0, ENERGY = 1, REPORT = 2 };

  template <int MODES, int OUTPUT>
  LUDING_ALWAYS_INLINE void contact(const Coeffs &c, const Touch &g, const Motion &p, double *history,
                                    const Scheme &scheme, double *f, double *ti, double *tj, Report &out)
  {
    const double *n = g.n;
    const double delta = g.delta;
    const double vrel[3] = {p.vi[0] - p.vj[0], p.vi[1] - p.vj[1], p.vi[2] - p.vj[2]};
    const double vrel_n = dot3(vrel, n);

    double k2;
    const double f_hys = hysteretic_force(c, delta, g.a12, history[0], k2);
    const double fn = f_hys - c.gamma_n * vrel_n - c.f0;
    for (int d = 0; d < 3; d++) f[d] = fn * n[d];

    out.delta = delta;
    out.sliding = 0;
    if constexpr (OUTPUT >= ENERGY) out.energy = 0.5 * f_hys * f_hys / k2;
    if constexpr (OUTPUT == REPORT) {
      out.delta_max = history[0];
      out.fn = fn;
      out.ft = out.fr = out.fo = 0.0;
    }
    for (int d = 0; d < 3; d++) ti[d] = tj[d] = 0.0;
    if constexpr (MODES == 0) return;

    const double f_normal = scheme.coulomb_net ? fn : fn + c.kc * delta + c.f0;
    const double f_coulomb = (f_normal > 0.0) ? f_normal : 0.0;
    const double ai = g.ai, aj = g.aj, aij = g.aij;
    double t[3];

    if constexpr ((MODES & SLIDE) != 0) {
      double *xi = history + slide_slot(MODES);
      // a'_i n x w_i + a'_j n x w_j = n x (a'_i w_i + a'_j w_j)
      const double w[3] = {ai * p.wi[0] + aj * p.wj[0], ai * p.wi[1] + aj * p.wj[1],
                           ai * p.wi[2] + aj * p.wj[2]};
      double nxw[3], vt[3], ft[3];
      cross3(n, w, nxw);
      for (int d = 0; d < 3; d++) vt[d] = vrel[d] - vrel_n * n[d] + nxw[d];
      rotate_into_plane(xi, n);
      if (stick_slip<3>(c.slide, f_coulomb, vt, xi, ft, scheme)) out.sliding |= SLIDE;
      cross3(n, ft, t);
      for (int d = 0; d < 3; d++) {
        f[d] += ft[d];
        ti[d] -= ai * t[d];
        tj[d] -= aj * t[d];
      }
      if constexpr (OUTPUT >= ENERGY) out.energy += 0.5 * c.slide.k * dot3(xi, xi);
      if constexpr (OUTPUT == REPORT) out.ft = std::sqrt(dot3(ft, ft));
    }

    if constexpr ((MODES & ROLL) != 0) {
      double *xi = history + roll_slot(MODES);
      double dw[3], nxw[3], vr[3], fr[3];
      for (int d = 0; d < 3; d++) dw[d] = p.wi[d] - p.wj[d];
      cross3(n, dw, nxw);
      for (int d = 0; d < 3; d++) vr[d] = -aij * nxw[d];
      rotate_into_plane(xi, n);
      if (stick_slip<3>(c.roll, f_coulomb, vr, xi, fr, scheme)) out.sliding |= ROLL;
      cross3(n, fr, t);
      for (int d = 0; d < 3; d++) {
        ti[d] += aij * t[d];
        tj[d] -= aij * t[d];
      }
      if constexpr (OUTPUT >= ENERGY) out.energy += 0.5 * c.roll.k * dot3(xi, xi);
      if constexpr (OUTPUT == REPORT) out.fr = std::sqrt(dot3(fr, fr));
    }

    if constexpr ((MODES & TWIST) != 0) {
      // the torsion spring lies along n: keep its component only
      double *xi = history + twist_slot(MODES);
      const double vo = aij * (dot3(n, p.wi) - dot3(n, p.wj));
      double fo;
      if (stick_slip<1>(c.twist, f_coulomb, &vo, xi, &fo, scheme)) out.sliding |= TWIST;
      for (int d = 0; d < 3; d++) {
        ti[d] += aij * fo * n[d];
        tj[d] -= aij * fo * n[d];
      }
      if constexpr (OUTPUT >= ENERGY) out.energy += 0.5 * c.twist.k * xi[0] * xi[0];
      if constexpr (OUTPUT == REPORT) out.fo = std::fabs(fo);
    }
  }

  // the mode set of styles whose contacts do not share one (a mixture of blocks): each set of
  // contacts runs with the kernel of its own modes
  constexpr int MIXED = -1;

  // call body(std::integral_constant<int, MODES>) for the run-time mode set, so that each set gets
  // its own kernel and switched-off modes cost nothing; the one switch from a mode set to its
  // kernel, on the host and (KOKKOS build) on the device
#ifdef __CUDACC__
#pragma nv_exec_check_disable
#endif
  template <class Body> LUDING_ALWAYS_INLINE void with_modes(int modes, Body &&body)
  {
    switch (modes) {
      case 0: body(std::integral_constant<int, 0>()); break;
      case SLIDE: body(std::integral_constant<int, SLIDE>()); break;
      case ROLL: body(std::integral_constant<int, ROLL>()); break;
      case SLIDE | ROLL: body(std::integral_constant<int, SLIDE | ROLL>()); break;
      case TWIST: body(std::integral_constant<int, TWIST>()); break;
      case SLIDE | TWIST: body(std::integral_constant<int, SLIDE | TWIST>()); break;
      case ROLL | TWIST: body(std::integral_constant<int, ROLL | TWIST>()); break;
      default: body(std::integral_constant<int, SLIDE | ROLL | TWIST>()); break;
    }
  }

}    // namespace Luding
}    // namespace LAMMPS_NS

#endif
