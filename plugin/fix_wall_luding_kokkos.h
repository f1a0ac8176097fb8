/* -*- c++ -*- ----------------------------------------------------------
   fix wall/luding/kk: fix wall/luding with its planes and z cylinder on the
   device, one thread per particle, through the same particle-wall functions
   (luding_wall.h) and kernel; a region wall runs fix wall/luding's host
   code (LAMMPS' regions are host objects).  Settings, coefficients, the
   time-step guard and restarts are fix wall/luding's.  See
   docs/fix_wall_luding.rst.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_WALL_LUDING_KOKKOS_H
#define LMP_FIX_WALL_LUDING_KOKKOS_H

#include "fix_wall_luding.h"
#include "kokkos_atom_rows.h"
#include "luding_model_kokkos.h"

namespace LAMMPS_NS {

template <class DeviceType> class FixWallLudingKokkos : public FixWallLuding, public AtomRowsKokkos<DeviceType> {
 public:
  FixWallLudingKokkos(class LAMMPS *, int, char **);
  ~FixWallLudingKokkos() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void reset_dt() override;

  // the contact slots live in a DualView (kokkos_atom_rows.h)
  void grow_arrays(int) override;

  // the device loop over the particles with the kernel of MODES (or, MIXED, each type's)
  template <int MODES> void eval_device(const Luding::FlatWalls &walls, bool advance);

 protected:
  void sync_rows() override { this->k_rows.sync_host(); }
  void rows_modified() override { this->k_rows.modify_host(); }

 private:
  Luding::DeviceModel<DeviceType> d_model;    // per type, copied at init
  void host_post_force(int vflag);
};

}    // namespace LAMMPS_NS

#endif
