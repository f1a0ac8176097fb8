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
#include "kokkos_base.h"
#include "kokkos_type.h"
#include "luding_model_kokkos.h"

namespace LAMMPS_NS {

template <class DeviceType> class FixWallLudingKokkos : public FixWallLuding, public KokkosBase {
 public:
  FixWallLudingKokkos(class LAMMPS *, int, char **);
  ~FixWallLudingKokkos() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void reset_dt() override;

  // the contact slots live in a DualView; the host's per-atom callbacks work on its host rows
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  // ... and on the device where LAMMPS sorts and exchanges atoms there (a GPU's default)
  void sort_kokkos(Kokkos::BinSort<KeyViewType, BinOp> &Sorter) override;
  int pack_exchange_kokkos(const int &nsend, DAT::tdual_xfloat_2d &k_buf, DAT::tdual_int_1d k_sendlist,
                           DAT::tdual_int_1d k_copylist, ExecutionSpace space) override;
  void unpack_exchange_kokkos(DAT::tdual_xfloat_2d &k_buf, DAT::tdual_int_1d &indices, int nrecv, int nrecv1,
                              int nextrarecv1, ExecutionSpace space) override;

  // the device loop over the particles with the kernel of MODES (or, MIXED, each type's)
  template <int MODES> void eval_device(const Luding::FlatWalls &walls, bool advance);

 private:
  // rows of nslot slots, contiguous on the device too (a particle's own record); on the device
  // always (as LAMMPS' DAT arrays), so that a sort there permutes them whichever variant runs
  Kokkos::DualView<double **, Kokkos::LayoutRight, LMPDeviceType> k_slots;
  Luding::DeviceModel<DeviceType> d_model;    // per type, copied at init
  void host_post_force(int vflag);
};

}    // namespace LAMMPS_NS

#endif
