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
  maxexchange = width + 1;    // a device exchange sends each atom's offset too
  // the base class made host-only rows: the DualView's take their place
  memory->destroy(rows);
  grow_arrays(atom->nmax);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

template <class DeviceType> FixGrowKokkos<DeviceType>::~FixGrowKokkos()
{
  if (copymode) return;
  this->destroy_rows(memoryKK, rows);
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::grow_arrays(int nmax)
{
  this->grow_rows(memoryKK, rows, nmax, width);
}

// what runs on the host reads the host's radii and masses: densities, a new segment
template <class DeviceType> void FixGrowKokkos<DeviceType>::init()
{
  atomKK->sync(Host, MASK_MASK | RADIUS_MASK | RMASS_MASK);
  sync_rows();
  FixGrow::init();
  rows_modified();
}

template <class DeviceType> void FixGrowKokkos<DeviceType>::reset_dt()
{
  atomKK->sync(Host, MASK_MASK | RADIUS_MASK);
  sync_rows();
  FixGrow::reset_dt();
  rows_modified();
}

// the guards re-check the time step from the host's masses
template <class DeviceType> void FixGrowKokkos<DeviceType>::notify_guards()
{
  atomKK->sync(Host, MASK_MASK | TYPE_MASK | RADIUS_MASK | RMASS_MASK);
  FixGrow::notify_guards();
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void FixGrowKokkos<DeviceType>::apply()
{
  this->k_rows.template sync<DeviceType>();
  atomKK->sync(execution_space, MASK_MASK | RADIUS_MASK | RMASS_MASK);
  auto radius = atomKK->k_radius.view<DeviceType>();
  auto rmass = atomKK->k_rmass.view<DeviceType>();
  auto mask = atomKK->k_mask.view<DeviceType>();
  const auto state = this->k_rows.template view<DeviceType>();
  const double g = scale();
  const int bit = groupbit;
  Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType>(0, atom->nlocal), KOKKOS_LAMBDA(const int i) {
    if (!(mask[i] & bit) || state(i, RHO) < 0.0) return;
    const double a = state(i, AREF) * g;
    radius[i] = a;
    rmass[i] = state(i, RHO) * MathConst::MY_4PI3 * a * a * a;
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
