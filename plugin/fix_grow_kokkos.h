/* -*- c++ -*- ----------------------------------------------------------
   fix grow/kk: fix grow with the radii and masses updated on the device.
   Each particle's density and reference radius live in a DualView: set on
   the host (a new growth segment, atoms the fix has not seen, restarts),
   moved on the device where LAMMPS sorts and exchanges atoms there; the
   growth step, the neighbor-list safety check and the build's positions
   stay on the device.  See docs/fix_grow.rst.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_GROW_KOKKOS_H
#define LMP_FIX_GROW_KOKKOS_H

#include "fix_grow.h"
#include "kokkos_base.h"
#include "kokkos_type.h"

namespace LAMMPS_NS {

template <class DeviceType> class FixGrowKokkos : public FixGrow, public KokkosBase {
 public:
  typedef ArrayTypes<DeviceType> AT;

  FixGrowKokkos(class LAMMPS *, int, char **);
  ~FixGrowKokkos() override;
  void init() override;
  void reset_dt() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  void sort_kokkos(Kokkos::BinSort<KeyViewType, BinOp> &Sorter) override;
  int pack_exchange_kokkos(const int &nsend, DAT::tdual_xfloat_2d &k_buf, DAT::tdual_int_1d k_sendlist,
                           DAT::tdual_int_1d k_copylist, ExecutionSpace space) override;
  void unpack_exchange_kokkos(DAT::tdual_xfloat_2d &k_buf, DAT::tdual_int_1d &indices, int nrecv, int nrecv1,
                              int nextrarecv1, ExecutionSpace space) override;

 protected:
  void apply() override;
  double max_displacement_sq() override;
  void copy_build_positions() override;
  void notify_guards() override;

 private:
  // per atom (rho, aref): the base class's rho and aref point into its host columns
  Kokkos::DualView<double **, Kokkos::LayoutLeft, LMPDeviceType> k_state;
  Kokkos::View<double *[3], DeviceType> d_xbuild;
  // the host's rho and aref: current before host code reads them, marked changed after it writes
  void host_read();
  void host_wrote();
};

}    // namespace LAMMPS_NS

#endif
