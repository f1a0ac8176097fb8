/* ----------------------------------------------------------------------
   fix grow/kk: the per-atom work of fix grow on the device
------------------------------------------------------------------------- */

#include "fix_grow_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "math_const.h"
#include "kokkos_atom_rows.h"
#include "memory.h"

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

// the DualView owns what rho and aref point to
template <class DeviceType> FixGrowKokkos<DeviceType>::~FixGrowKokkos()
{
  rho = aref = nullptr;
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::host_read()
{
  k_state.sync_host();
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::host_wrote()
{
  k_state.modify_host();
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
  if (k_state.extent(0) == 0) k_state = decltype(k_state)("grow/kk:state", nmax, 2);
  else k_state.resize(nmax, 2);
  rho = k_state.h_view.data();    // LayoutLeft: column 1 follows column 0
  aref = rho + k_state.h_view.stride(1);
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
   ... and on the device (a GPU's default)
------------------------------------------------------------------------- */

template <class DeviceType>
void FixGrowKokkos<DeviceType>::sort_kokkos(Kokkos::BinSort<KeyViewType, BinOp> &Sorter)
{
  Luding::sort_rows(k_state, Sorter);
}

template <class DeviceType>
int FixGrowKokkos<DeviceType>::pack_exchange_kokkos(const int &nsend, DAT::tdual_xfloat_2d &k_buf,
                                                     DAT::tdual_int_1d k_sendlist, DAT::tdual_int_1d k_copylist,
                                                     ExecutionSpace space)
{
  return Luding::pack_rows<DeviceType>(k_state, nsend, k_buf, k_sendlist, k_copylist, space);
}

template <class DeviceType>
void FixGrowKokkos<DeviceType>::unpack_exchange_kokkos(DAT::tdual_xfloat_2d &k_buf, DAT::tdual_int_1d &indices,
                                                        int nrecv, int nrecv1, int nextrarecv1,
                                                        ExecutionSpace /*space*/)
{
  Luding::unpack_rows<DeviceType>(k_state, k_buf, indices, nrecv, nrecv1, nextrarecv1);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void FixGrowKokkos<DeviceType>::apply()
{
  k_state.template sync<DeviceType>();
  atomKK->sync(execution_space, MASK_MASK | RADIUS_MASK | RMASS_MASK);
  auto radius = atomKK->k_radius.view<DeviceType>();
  auto rmass = atomKK->k_rmass.view<DeviceType>();
  auto mask = atomKK->k_mask.view<DeviceType>();
  const auto state = k_state.template view<DeviceType>();
  const double g = scale();
  const int bit = groupbit;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, atom->nlocal), KOKKOS_LAMBDA(const int i) {
    if (!(mask[i] & bit) || state(i, 0) < 0.0) return;
    const double a = state(i, 1) * g;
    radius[i] = a;
    rmass[i] = state(i, 0) * MathConst::MY_4PI3 * a * a * a;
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
