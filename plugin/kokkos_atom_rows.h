/* -*- c++ -*- ----------------------------------------------------------
   The rows of a FixAtomRows fix in its kk variant (fix grow/kk, fix
   wall/luding/kk): a DualView whose host rows the base class's per-atom
   callbacks work on, and that LAMMPS sorts and exchanges on the device
   where it does so with the atoms (a GPU's default).  A device exchange's
   buffer holds, per atom sent, the offset of its row and then the row; a
   sent atom's place is refilled from copylist's atom.
------------------------------------------------------------------------- */

#ifndef LMP_KOKKOS_ATOM_ROWS_H
#define LMP_KOKKOS_ATOM_ROWS_H

#include "kokkos_base.h"
#include "kokkos_type.h"
#include "memory_kokkos.h"

namespace LAMMPS_NS {

template <class DeviceType> class AtomRowsKokkos : public KokkosBase {
 public:
  void sort_kokkos(Kokkos::BinSort<KeyViewType, BinOp> &sorter) override
  {
    k_rows.sync_device();    // on the device always, where LAMMPS sorts
    sorter.sort(LMPDeviceType(), k_rows.d_view);
    k_rows.modify_device();
  }

  int pack_exchange_kokkos(const int &nsend, DAT::tdual_xfloat_2d &k_buf, DAT::tdual_int_1d k_sendlist,
                           DAT::tdual_int_1d k_copylist, ExecutionSpace space) override
  {
    k_buf.sync<DeviceType>();
    k_sendlist.sync<DeviceType>();
    k_copylist.sync<DeviceType>();
    k_rows.template sync<DeviceType>();
    const typename ArrayTypes<DeviceType>::t_xfloat_1d_um buf(k_buf.view<DeviceType>().data(),
                                                               k_buf.extent(0) * k_buf.extent(1));
    const auto sendlist = k_sendlist.view<DeviceType>();
    const auto copylist = k_copylist.view<DeviceType>();
    const auto row = k_rows.template view<DeviceType>();
    const int width = static_cast<int>(row.extent(1));
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nsend), KOKKOS_LAMBDA(const int k) {
      const int i = sendlist(k);
      const int m = nsend + k * width;
      buf(k) = m;
      for (int s = 0; s < width; s++) buf(m + s) = row(i, s);
      const int j = copylist(k);
      if (j > -1)
        for (int s = 0; s < width; s++) row(i, s) = row(j, s);
    });
    k_buf.modify<DeviceType>();
    if (space == Host) k_buf.sync<LMPHostType>();
    else k_buf.sync<LMPDeviceType>();
    k_rows.template modify<DeviceType>();
    return nsend * (width + 1);
  }

  // the rows of the nrecv atoms received into their places (indices; -1: not kept), the
  // second neighbour's after the first's (from nextrarecv1 on)
  void unpack_exchange_kokkos(DAT::tdual_xfloat_2d &k_buf, DAT::tdual_int_1d &indices, int nrecv, int nrecv1,
                              int nextrarecv1, ExecutionSpace /*space*/) override
  {
    k_buf.sync<DeviceType>();
    indices.sync<DeviceType>();
    k_rows.template sync<DeviceType>();
    const typename ArrayTypes<DeviceType>::t_xfloat_1d_um buf(k_buf.view<DeviceType>().data(),
                                                               k_buf.extent(0) * k_buf.extent(1));
    const auto index_of = indices.view<DeviceType>();
    const auto row = k_rows.template view<DeviceType>();
    const int width = static_cast<int>(row.extent(1));
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nrecv), KOKKOS_LAMBDA(const int k) {
      const int index = index_of(k);
      if (index < 0) return;
      const int m = (k < nrecv1) ? static_cast<int>(buf(k))
                                 : nextrarecv1 + static_cast<int>(buf(nextrarecv1 + k - nrecv1));
      for (int s = 0; s < width; s++) row(index, s) = buf(m + s);
    });
    k_rows.template modify<DeviceType>();
  }

 protected:
  // nmax rows of width values, rows pointing at the host's; a free row is all zeros
  void grow_rows(MemoryKokkos *memory, double **&rows, int nmax, int width)
  {
    k_rows.sync_host();
    memory->grow_kokkos(k_rows, rows, nmax, width, "atom_rows/kk:rows");
    k_rows.modify_host();
  }
  void destroy_rows(MemoryKokkos *memory, double **&rows) { memory->destroy_kokkos(k_rows, rows); }

  // rows contiguous on the device too (an atom's own record); on the device always (as
  // LAMMPS' DAT arrays), so that a sort there permutes them whichever variant runs
  Kokkos::DualView<double **, Kokkos::LayoutRight, LMPDeviceType> k_rows;
};

}    // namespace LAMMPS_NS

#endif
