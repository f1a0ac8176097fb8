/* -*- c++ -*- ----------------------------------------------------------
   A particle's contacts with walls, shared by fix wall/luding and
   wall/luding/kk (device functions in the KOKKOS build, as the kernel):
   where a plane or a z cylinder touches the particle, and what its wall
   contacts do this step (their history slots, the contact law, the walls'
   reaction).  See docs/fix_wall_luding.rst.
------------------------------------------------------------------------- */

#ifndef LMP_LUDING_WALL_H
#define LMP_LUDING_WALL_H

#include "luding_contact.h"

namespace LAMMPS_NS {
namespace Luding {

  // doubles per wall contact slot of a particle: wall id + 1 (0: free), then the history
  constexpr int WALL_SLOT = 1 + history_size(SLIDE | ROLL | TWIST);

  // one wall a particle touches
  struct WallHit {
    int id;             // which wall (plane lo 0, hi 1; cylinder 0; region surface id)
    double n[3];        // unit normal from the wall into the particle
    double distance;    // centre to wall
    double v[3];        // wall velocity at the contact point
  };

  // the planes of one axis (either bound may be absent) or a z cylinder, placed for this step
  struct FlatWalls {
    bool cylinder;             // a z cylinder of radius (else planes normal to axis)
    int axis;
    bool lo_given, hi_given;
    double lo, hi, v_lo[3], v_hi[3];
    double radius;             // the cylinder's
    double v_turn;             // the cylinder turning about z at this surface speed (shear x or y), or 0
  };

  // the walls of w that a particle at x of this radius touches (at most 2)
  LUDING_FUNCTION int flat_hits(const FlatWalls &w, const double *x, double radius, WallHit *found)
  {
    int nfound = 0;
    auto add = [&](int id, const double *n, double distance, const double *v) {
      WallHit &c = found[nfound++];
      c.id = id;
      c.distance = distance;
      for (int d = 0; d < 3; d++) {
        c.n[d] = n[d];
        c.v[d] = v[d];
      }
    };
    if (!w.cylinder) {
      double n[3] = {0.0, 0.0, 0.0};
      // a centre beyond the wall still feels it (a deep overlap, reported)
      if (w.lo_given && x[w.axis] - w.lo < radius) {
        n[w.axis] = 1.0;
        add(0, n, x[w.axis] - w.lo, w.v_lo);
      }
      if (w.hi_given && w.hi - x[w.axis] < radius) {
        n[w.axis] = -1.0;
        add(1, n, w.hi - x[w.axis], w.v_hi);
      }
      return nfound;
    }
    const double rho = std::sqrt(x[0] * x[0] + x[1] * x[1]);
    if (rho > 0.0 && w.radius - rho < radius) {
      const double n[3] = {-x[0] / rho, -x[1] / rho, 0.0};
      double v[3] = {w.v_lo[0], w.v_lo[1], w.v_lo[2]};
      if (w.v_turn != 0.0) {
        v[0] = -w.v_turn * x[1] / rho;
        v[1] = w.v_turn * x[0] / rho;
        v[2] = 0.0;
      }
      add(0, n, w.radius - rho, v);
    }
    return nfound;
  }

  // what a particle's wall contacts add up to this step
  struct WallTally {
    double force[3];    // on the walls
    double normal;      // the contact forces along the walls' normals: the load pressing the walls
    int contacts;
    int deep;           // overlaps beyond the particle radius, and the deepest of them in radii
    double deepest;
    bool full;          // a hit found no free slot
  };

  // One particle's wall contacts (nhits hits) with the kernel of MODES (MIXED: of the particle's
  // modes): slots of walls it no longer touches are freed (advance), each hit takes its slot (or a
  // free one), and the contact law adds its force and torque to f and t; a set-up (not advance)
  // leaves the slots as they were.
  template <int MODES>
  LUDING_FUNCTION void wall_contacts(int modes, const Coeffs &c, const WallHit *hits, int nhits, double *slots,
                                     int nslot, const double *v, const double *omega, double radius,
                                     const Scheme &scheme, bool advance, double *f, double *t, WallTally &tally)
  {
    if constexpr (MODES == MIXED) {
      with_modes(modes, [&](auto m) {
        wall_contacts<decltype(m)::value>(modes, c, hits, nhits, slots, nslot, v, omega, radius, scheme, advance, f,
                                          t, tally);
      });
    } else {
      for (int k = 0; k < nslot; k++) {
        double *slot = slots + k * WALL_SLOT;
        if (slot[0] == 0.0 || !advance) continue;
        bool touching = false;
        for (int h = 0; h < nhits; h++) touching |= (static_cast<int>(slot[0]) == hits[h].id + 1);
        if (!touching)
          for (int s = 0; s < WALL_SLOT; s++) slot[s] = 0.0;
      }
      const double still[3] = {0.0, 0.0, 0.0};    // the wall does not spin
      for (int h = 0; h < nhits; h++) {
        const WallHit &hit = hits[h];
        double *slot = nullptr, *free_slot = nullptr;
        for (int k = 0; k < nslot && !slot; k++) {
          double *s = slots + k * WALL_SLOT;
          if (static_cast<int>(s[0]) == hit.id + 1) slot = s;
          else if (s[0] == 0.0 && !free_slot) free_slot = s;
        }
        if (!slot) {
          if (!free_slot) {
            tally.full = true;
            continue;
          }
          slot = free_slot;
          slot[0] = hit.id + 1;
        }
        double scratch[WALL_SLOT];
        if (!advance) {
          for (int s = 0; s < WALL_SLOT; s++) scratch[s] = slot[s];
          slot = scratch;
        }
        const Touch touch = wall_touch(hit.n, hit.distance, radius);
        const Motion motion{v, hit.v, omega, still};
        double fc[3], ti[3], tj[3];
        Report report;
        contact<MODES, FORCES>(c, touch, motion, slot + 1, scheme, fc, ti, tj, report);
        for (int d = 0; d < 3; d++) {
          f[d] += fc[d];
          t[d] += ti[d];
          tally.force[d] -= fc[d];
        }
        tally.normal += fc[0] * hit.n[0] + fc[1] * hit.n[1] + fc[2] * hit.n[2];
        tally.contacts++;
        if (touch.delta > radius) {
          tally.deep++;
          tally.deepest = (touch.delta / radius > tally.deepest) ? touch.delta / radius : tally.deepest;
        }
      }
    }
  }

}    // namespace Luding
}    // namespace LAMMPS_NS

#endif
