/* -*- c++ -*- ----------------------------------------------------------
   fix grow: exponential growth of particle radii at fixed material density
   (da/dt = g_r a) in a periodic box or a container region.  See docs/fix_grow.rst.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_GROW_H
#define LMP_FIX_GROW_H

#include "fix_atom_rows.h"

#include <string>

namespace LAMMPS_NS {

class FixGrow : public FixAtomRows {
 public:
  FixGrow(class LAMMPS *, int, char **);
  ~FixGrow() override;

  int setmask() override;
  void init() override;
  void setup(int) override;
  void setup_post_neighbor() override;
  void post_integrate() override;
  void post_neighbor() override;
  void reset_dt() override;
  double compute_vector(int) override;
  void *extract(const char *, int &) override;

  void write_restart(FILE *) override;
  void restart(char *) override;

  double memory_usage() override;

 protected:
  double rate;       // g_r: da/dt = rate * a
  double target;     // numax (rate > 0) or numin (rate < 0); 0 = none
  int growing;       // 1 while radii change, 0 once the target is reached

  // per-atom rows (rho, aref) travel with their atoms; rho alone goes into restart files
  enum { RHO, AREF };
  double &rho(int i) { return rows[i][RHO]; }     // material density, fixed when the fix first sees the atom
  double &aref(int i) { return rows[i][AREF]; }   // radius at the base of the current growth segment
  void fresh_row(int) override;
  double **xbuild;   // positions at the last neighbor-list build
  int nmax_build;
  bool have_build;   // xbuild holds the last build's positions

  // growth segment: radius = aref * exp(lnscale), lnscale = nevents * dlog,
  // so radii follow the closed form to rounding, however many steps pass
  double dlog;       // rate * dt * nevery: growth of ln(a) per event
  bigint nevents;    // growth events since the base
  double lnscale;    // ln(a / aref) now
  double volref;     // sum of (4/3) pi aref^3 over the group
  double sumref;     // sum of aref over the group
  double amaxref;    // largest aref in the group
  double aother;     // largest radius outside the group (does not change)
  double mminref;    // smallest mass in the group at the base
  bigint count;      // atoms in the group

  std::string region_id;   // the container of the volume fraction ("": the periodic box)
  double region_volume;    // the region's volume, measured when a run starts

  double amax_build;    // largest radius at the last neighbor-list build
  double mmin_check;    // smallest mass when the pair last checked the time step
  double extract_radius;

  double container() const;
  double measure_region();
  std::string cutoff_remedy() const;
  double volume_fraction() const;
  double scale() const;
  void set_densities();
  void rebase();
  void fold();
  void grow_event();
  void check_neighbor_safety();
  void record_build();
  // the per-atom work, on the host here and on the device in fix grow/kk
  virtual void apply();                     // radii and masses of the group from aref, rho and the scale
  virtual double max_displacement_sq();     // the largest squared displacement since the last build
  virtual void copy_build_positions();      // remember the positions of this build
  virtual void notify_guards();
  bool reached(double nu, double slack) const;
};

}    // namespace LAMMPS_NS

#endif
