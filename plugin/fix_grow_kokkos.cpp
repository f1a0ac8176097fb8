/* ----------------------------------------------------------------------
   fix grow/kk: the per-atom work of fix grow on the device
------------------------------------------------------------------------- */

#include "fix_grow_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "math_const.h"

using namespace LAMMPS_NS;

template <class DeviceType>
FixGrowKokkos<DeviceType>::FixGrowKokkos(LAMMPS *lmp, int narg, char **arg) :
    FixGrow(lmp, narg, arg), stale(true)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = X_MASK | MASK_MASK | RADIUS_MASK | RMASS_MASK;
  datamask_modify = RADIUS_MASK | RMASS_MASK;
}

// what runs on the host reads the host's radii and masses: densities, a new segment
template <class DeviceType> void FixGrowKokkos<DeviceType>::init()
{
  atomKK->sync(Host, MASK_MASK | RADIUS_MASK | RMASS_MASK);
  FixGrow::init();
  stale = true;
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::reset_dt()
{
  atomKK->sync(Host, MASK_MASK | RADIUS_MASK);
  FixGrow::reset_dt();
  stale = true;
}

// the guards re-check the time step from the host's masses
template <class DeviceType> void FixGrowKokkos<DeviceType>::notify_guards()
{
  atomKK->sync(Host, MASK_MASK | TYPE_MASK | RADIUS_MASK | RMASS_MASK);
  FixGrow::notify_guards();
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void FixGrowKokkos<DeviceType>::grow_arrays(int nmax)
{
  FixGrow::grow_arrays(nmax);
  stale = true;
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::copy_arrays(int i, int j, int delflag)
{
  FixGrow::copy_arrays(i, j, delflag);
  stale = true;
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::set_arrays(int i)
{
  atomKK->sync(Host, RADIUS_MASK);
  FixGrow::set_arrays(i);
  stale = true;
}

template <class DeviceType> int FixGrowKokkos<DeviceType>::unpack_exchange(int nlocal, double *buf)
{
  stale = true;
  return FixGrow::unpack_exchange(nlocal, buf);
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::unpack_restart(int nlocal, int nth)
{
  FixGrow::unpack_restart(nlocal, nth);
  stale = true;
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::upload()
{
  if (!stale) return;
  const int n = atom->nlocal;
  if (static_cast<int>(d_rho.extent(0)) < atom->nmax) {
    d_rho = Kokkos::View<double *, DeviceType>("grow/kk:rho", atom->nmax);
    d_aref = Kokkos::View<double *, DeviceType>("grow/kk:aref", atom->nmax);
  }
  using HostUnmanaged = Kokkos::View<const double *, Kokkos::HostSpace, Kokkos::MemoryTraits<Kokkos::Unmanaged>>;
  Kokkos::deep_copy(Kokkos::subview(d_rho, std::make_pair(0, n)), HostUnmanaged(rho, n));
  Kokkos::deep_copy(Kokkos::subview(d_aref, std::make_pair(0, n)), HostUnmanaged(aref, n));
  stale = false;
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void FixGrowKokkos<DeviceType>::apply()
{
  upload();
  atomKK->sync(execution_space, MASK_MASK | RADIUS_MASK | RMASS_MASK);
  auto radius = atomKK->k_radius.view<DeviceType>();
  auto rmass = atomKK->k_rmass.view<DeviceType>();
  auto mask = atomKK->k_mask.view<DeviceType>();
  auto rho_ = d_rho, aref_ = d_aref;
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
