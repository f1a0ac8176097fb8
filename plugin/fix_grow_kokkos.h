/* -*- c++ -*- ----------------------------------------------------------
   fix grow/kk: fix grow with the radii and masses updated on the device.
   Each particle's density and reference radius live in a DualView
   (kokkos_atom_rows.h): set on the host (a new growth segment, atoms the
   fix has not seen, restarts), moved on the device where LAMMPS sorts and
   exchanges atoms there; the growth step, the neighbor-list safety check
   and the build's positions stay on the device.  See docs/fix_grow.rst.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_GROW_KOKKOS_H
#define LMP_FIX_GROW_KOKKOS_H

#include "fix_grow.h"
#include "kokkos_atom_rows.h"

namespace LAMMPS_NS {

template <class DeviceType> class FixGrowKokkos : public FixGrow, public AtomRowsKokkos<DeviceType> {
 public:
  FixGrowKokkos(class LAMMPS *, int, char **);
  ~FixGrowKokkos() override;
  void init() override;
  void reset_dt() override;
  void grow_arrays(int) override;

 protected:
  void sync_rows() override { this->k_rows.sync_host(); }
  void rows_modified() override { this->k_rows.modify_host(); }
  void apply() override;
  double max_displacement_sq() override;
  void copy_build_positions() override;
  void notify_guards() override;

 private:
  Kokkos::View<double *[3], DeviceType> d_xbuild;
};

}    // namespace LAMMPS_NS

#endif
