/* -*- c++ -*- ----------------------------------------------------------
   fix grow/kk: fix grow with the radii and masses updated on the device.
   Each particle's density and reference radius change only on the host
   (atoms arriving, a new growth segment) and are copied to the device
   then; the growth step, the neighbor-list safety check and the build's
   positions stay on the device.  See docs/fix_grow.md.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_GROW_KOKKOS_H
#define LMP_FIX_GROW_KOKKOS_H

#include "fix_grow.h"
#include "kokkos_type.h"

namespace LAMMPS_NS {

template <class DeviceType> class FixGrowKokkos : public FixGrow {
 public:
  typedef ArrayTypes<DeviceType> AT;

  FixGrowKokkos(class LAMMPS *, int, char **);
  void init() override;
  void reset_dt() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int unpack_exchange(int, double *) override;
  void unpack_restart(int, int) override;

 protected:
  void apply() override;
  double max_displacement_sq() override;
  void copy_build_positions() override;
  void notify_guards() override;

 private:
  Kokkos::View<double *, DeviceType> d_rho, d_aref;
  Kokkos::View<double *[3], DeviceType> d_xbuild;
  bool stale;    // the host's rho or aref changed since the last copy to the device
  void upload();
};

}    // namespace LAMMPS_NS

#endif
