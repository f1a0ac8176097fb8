/* -*- c++ -*- ----------------------------------------------------------
   Per-atom rows of doubles that travel with their atoms on the device, for
   the plugin's kk fixes (grow/kk, wall/luding/kk): sorted as LAMMPS' BinSort
   sorts the atoms, and packed for and unpacked from a device exchange.  The
   exchange buffer holds, per atom sent, the offset of its row and then the
   row; a sent atom's place is refilled from copylist's atom.
------------------------------------------------------------------------- */

#ifndef LMP_KOKKOS_ATOM_ROWS_H
#define LMP_KOKKOS_ATOM_ROWS_H

#include "kokkos_base.h"
#include "kokkos_type.h"

namespace LAMMPS_NS {
namespace Luding {

  // rows: a DualView on LMPDeviceType (atoms x values); the sort runs on the device always
  template <class Rows> void sort_rows(Rows &rows, Kokkos::BinSort<KokkosBase::KeyViewType, KokkosBase::BinOp> &sorter)
  {
    rows.sync_device();
    sorter.sort(LMPDeviceType(), rows.d_view);
    rows.modify_device();
  }

  // the rows of the nsend atoms of sendlist into buf; returns the doubles written
  template <class DeviceType, class Rows>
  int pack_rows(Rows &rows, int nsend, DAT::tdual_xfloat_2d &k_buf, DAT::tdual_int_1d k_sendlist,
                DAT::tdual_int_1d k_copylist, ExecutionSpace space)
  {
    k_buf.sync<DeviceType>();
    k_sendlist.sync<DeviceType>();
    k_copylist.sync<DeviceType>();
    rows.template sync<DeviceType>();
    const typename ArrayTypes<DeviceType>::t_xfloat_1d_um buf(k_buf.view<DeviceType>().data(),
                                                               k_buf.extent(0) * k_buf.extent(1));
    const auto sendlist = k_sendlist.view<DeviceType>();
    const auto copylist = k_copylist.view<DeviceType>();
    const auto row = rows.template view<DeviceType>();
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
    rows.template modify<DeviceType>();
    return nsend * (width + 1);
  }

  // the rows of the nrecv atoms received into their places (indices; -1: not kept), the
  // second neighbour's after the first's (from nextrarecv1 on)
  template <class DeviceType, class Rows>
  void unpack_rows(Rows &rows, DAT::tdual_xfloat_2d &k_buf, DAT::tdual_int_1d &indices, int nrecv, int nrecv1,
                   int nextrarecv1)
  {
    k_buf.sync<DeviceType>();
    indices.sync<DeviceType>();
    rows.template sync<DeviceType>();
    const typename ArrayTypes<DeviceType>::t_xfloat_1d_um buf(k_buf.view<DeviceType>().data(),
                                                               k_buf.extent(0) * k_buf.extent(1));
    const auto index_of = indices.view<DeviceType>();
    const auto row = rows.template view<DeviceType>();
    const int width = static_cast<int>(row.extent(1));
    Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nrecv), KOKKOS_LAMBDA(const int k) {
      const int index = index_of(k);
      if (index < 0) return;
      const int m = (k < nrecv1) ? static_cast<int>(buf(k))
                                 : nextrarecv1 + static_cast<int>(buf(nextrarecv1 + k - nrecv1));
      for (int s = 0; s < width; s++) row(index, s) = buf(m + s);
    });
    rows.template modify<DeviceType>();
  }

}    // namespace Luding
}    // namespace LAMMPS_NS

#endif
