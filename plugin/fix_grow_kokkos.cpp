/* ----------------------------------------------------------------------
   fix grow/kk: the per-atom work of fix grow on the device
------------------------------------------------------------------------- */

#include "fix_grow_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "math_const.h"
#include "memory_kokkos.h"

using namespace LAMMPS_NS;

template <class DeviceType>
FixGrowKokkos<DeviceType>::FixGrowKokkos(LAMMPS *lmp, int narg, char **arg) : FixGrow(lmp, narg, arg)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = X_MASK | MASK_MASK | RADIUS_MASK | RMASS_MASK;
  datamask_modify = RADIUS_MASK | RMASS_MASK;
  sort_device = exchange_comm_device = 1;
  maxexchange = 3;    // a device exchange sends each atom's offset too
  // the base class made host-only arrays: the DualViews' take their place
  memory->destroy(rho);
  memory->destroy(aref);
  rho = aref = nullptr;
  grow_arrays(atom->nmax);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

template <class DeviceType> FixGrowKokkos<DeviceType>::~FixGrowKokkos()
{
  memoryKK->destroy_kokkos(k_rho, rho);
  memoryKK->destroy_kokkos(k_aref, aref);
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::host_read()
{
  k_rho.sync_host();
  k_aref.sync_host();
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::host_wrote()
{
  k_rho.modify_host();
  k_aref.modify_host();
}

// what runs on the host reads the host's radii and masses: densities, a new segment
template <class DeviceType> void FixGrowKokkos<DeviceType>::init()
{
  atomKK->sync(Host, MASK_MASK | RADIUS_MASK | RMASS_MASK);
  host_read();
  FixGrow::init();
  host_wrote();
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::reset_dt()
{
  atomKK->sync(Host, MASK_MASK | RADIUS_MASK);
  host_read();
  FixGrow::reset_dt();
  host_wrote();
}

// the guards re-check the time step from the host's masses
template <class DeviceType> void FixGrowKokkos<DeviceType>::notify_guards()
{
  atomKK->sync(Host, MASK_MASK | TYPE_MASK | RADIUS_MASK | RMASS_MASK);
  FixGrow::notify_guards();
}

/* ----------------------------------------------------------------------
   per-atom callbacks on the host (a CPU run sorts and exchanges there)
------------------------------------------------------------------------- */

template <class DeviceType> void FixGrowKokkos<DeviceType>::grow_arrays(int nmax)
{
  host_read();
  memoryKK->grow_kokkos(k_rho, rho, nmax, "grow/kk:rho");
  memoryKK->grow_kokkos(k_aref, aref, nmax, "grow/kk:aref");
  host_wrote();
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::copy_arrays(int i, int j, int delflag)
{
  host_read();
  FixGrow::copy_arrays(i, j, delflag);
  host_wrote();
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::set_arrays(int i)
{
  atomKK->sync(Host, RADIUS_MASK);
  host_read();
  FixGrow::set_arrays(i);
  host_wrote();
}

template <class DeviceType> int FixGrowKokkos<DeviceType>::pack_exchange(int i, double *buf)
{
  host_read();
  return FixGrow::pack_exchange(i, buf);
}

template <class DeviceType> int FixGrowKokkos<DeviceType>::unpack_exchange(int nlocal, double *buf)
{
  host_read();
  const int n = FixGrow::unpack_exchange(nlocal, buf);
  host_wrote();
  return n;
}

template <class DeviceType> int FixGrowKokkos<DeviceType>::pack_restart(int i, double *buf)
{
  host_read();
  return FixGrow::pack_restart(i, buf);
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::unpack_restart(int nlocal, int nth)
{
  host_read();
  FixGrow::unpack_restart(nlocal, nth);
  host_wrote();
}

/* ----------------------------------------------------------------------
   ... and on the device (a GPU's default).  An exchange's buffer holds, per
   atom sent, the offset of its record and then the record (rho, aref); a
   sent atom's place is refilled from copylist's atom
------------------------------------------------------------------------- */

template <class DeviceType>
void FixGrowKokkos<DeviceType>::sort_kokkos(Kokkos::BinSort<KeyViewType, BinOp> &Sorter)
{
  k_rho.sync_device();
  k_aref.sync_device();
  Sorter.sort(LMPDeviceType(), k_rho.d_view);
  Sorter.sort(LMPDeviceType(), k_aref.d_view);
  k_rho.modify_device();
  k_aref.modify_device();
}

template <class DeviceType>
int FixGrowKokkos<DeviceType>::pack_exchange_kokkos(const int &nsend, DAT::tdual_xfloat_2d &k_buf,
                                                     DAT::tdual_int_1d k_sendlist, DAT::tdual_int_1d k_copylist,
                                                     ExecutionSpace space)
{
  k_buf.sync<DeviceType>();
  k_sendlist.sync<DeviceType>();
  k_copylist.sync<DeviceType>();
  k_rho.template sync<DeviceType>();
  k_aref.template sync<DeviceType>();
  const typename ArrayTypes<DeviceType>::t_xfloat_1d_um buf(k_buf.view<DeviceType>().data(),
                                                             k_buf.extent(0) * k_buf.extent(1));
  const auto sendlist = k_sendlist.view<DeviceType>();
  const auto copylist = k_copylist.view<DeviceType>();
  const auto rho_ = k_rho.template view<DeviceType>();
  const auto aref_ = k_aref.template view<DeviceType>();
  const int n = nsend;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, n), KOKKOS_LAMBDA(const int k) {
    const int i = sendlist(k);
    const int m = n + 2 * k;
    buf(k) = m;
    buf(m) = rho_(i);
    buf(m + 1) = aref_(i);
    const int j = copylist(k);
    if (j > -1) {
      rho_(i) = rho_(j);
      aref_(i) = aref_(j);
    }
  });
  k_buf.modify<DeviceType>();
  if (space == Host) k_buf.sync<LMPHostType>();
  else k_buf.sync<LMPDeviceType>();
  k_rho.template modify<DeviceType>();
  k_aref.template modify<DeviceType>();
  return 3 * n;
}

template <class DeviceType>
void FixGrowKokkos<DeviceType>::unpack_exchange_kokkos(DAT::tdual_xfloat_2d &k_buf, DAT::tdual_int_1d &indices,
                                                        int nrecv, int nrecv1, int nextrarecv1,
                                                        ExecutionSpace /*space*/)
{
  k_buf.sync<DeviceType>();
  indices.sync<DeviceType>();
  k_rho.template sync<DeviceType>();
  k_aref.template sync<DeviceType>();
  const typename ArrayTypes<DeviceType>::t_xfloat_1d_um buf(k_buf.view<DeviceType>().data(),
                                                             k_buf.extent(0) * k_buf.extent(1));
  const auto index_of = indices.view<DeviceType>();
  const auto rho_ = k_rho.template view<DeviceType>();
  const auto aref_ = k_aref.template view<DeviceType>();
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, nrecv), KOKKOS_LAMBDA(const int k) {
    const int index = index_of(k);
    if (index < 0) return;
    // the records of the second neighbour's atoms follow those of the first
    const int m = (k < nrecv1) ? static_cast<int>(buf(k))
                               : nextrarecv1 + static_cast<int>(buf(nextrarecv1 + k - nrecv1));
    rho_(index) = buf(m);
    aref_(index) = buf(m + 1);
  });
  k_rho.template modify<DeviceType>();
  k_aref.template modify<DeviceType>();
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void FixGrowKokkos<DeviceType>::apply()
{
  k_rho.template sync<DeviceType>();
  k_aref.template sync<DeviceType>();
  atomKK->sync(execution_space, MASK_MASK | RADIUS_MASK | RMASS_MASK);
  auto radius = atomKK->k_radius.view<DeviceType>();
  auto rmass = atomKK->k_rmass.view<DeviceType>();
  auto mask = atomKK->k_mask.view<DeviceType>();
  const auto rho_ = k_rho.template view<DeviceType>();
  const auto aref_ = k_aref.template view<DeviceType>();
  const double g = scale();
  const int bit = groupbit;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, atom->nlocal), KOKKOS_LAMBDA(const int i) {
    if (!(mask[i] & bit) || rho_[i] < 0.0) return;
    const double a = aref_[i] * g;
    radius[i] = a;
    rmass[i] = rho_[i] * MathConst::MY_4PI3 * a * a * a;
  });
  atomKK->modified(execution_space, RADIUS_MASK | RMASS_MASK);
}

template <class DeviceType> double FixGrowKokkos<DeviceType>::max_displacement_sq()
{
  atomKK->sync(execution_space, X_MASK);
  auto x = atomKK->k_x.view<DeviceType>();
  auto xb = d_xbuild;
  double dmaxsq = 0.0;
  Kokkos::parallel_reduce(
      Kokkos::RangePolicy<DeviceType>(0, atom->nlocal),
      KOKKOS_LAMBDA(const int i, double &m) {
        const double dx = x(i, 0) - xb(i, 0), dy = x(i, 1) - xb(i, 1), dz = x(i, 2) - xb(i, 2);
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (d2 > m) m = d2;
      },
      Kokkos::Max<double>(dmaxsq));
  return dmaxsq;
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::copy_build_positions()
{
  if (static_cast<int>(d_xbuild.extent(0)) < atom->nmax)
    d_xbuild = Kokkos::View<double *[3], DeviceType>("grow/kk:xbuild", atom->nmax);
  atomKK->sync(execution_space, X_MASK);
  auto x = atomKK->k_x.view<DeviceType>();
  auto xb = d_xbuild;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, atom->nlocal), KOKKOS_LAMBDA(const int i) {
    for (int d = 0; d < 3; d++) xb(i, d) = x(i, d);
  });
}

namespace LAMMPS_NS {
template class FixGrowKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class FixGrowKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
