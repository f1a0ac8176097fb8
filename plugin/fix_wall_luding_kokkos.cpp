/* ----------------------------------------------------------------------
   fix wall/luding/kk: the planes and the cylinder of fix wall/luding on the
   device; regions on the host
------------------------------------------------------------------------- */

#include "fix_wall_luding_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "error.h"
#include "memory_kokkos.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace Luding;

template <class DeviceType>
FixWallLudingKokkos<DeviceType>::FixWallLudingKokkos(LAMMPS *lmp, int narg, char **arg) :
    FixWallLuding(lmp, narg, arg)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = X_MASK | V_MASK | OMEGA_MASK | F_MASK | TORQUE_MASK | RADIUS_MASK | TYPE_MASK | MASK_MASK;
  datamask_modify = F_MASK | TORQUE_MASK;
  sort_device = exchange_comm_device = 1;
  maxexchange = width + 1;    // a device exchange sends each atom's offset too
  // the base class made host-only rows (all free): the DualView's take their place
  memory->destroy(rows);
  grow_arrays(atom->nmax);
}

template <class DeviceType> FixWallLudingKokkos<DeviceType>::~FixWallLudingKokkos()
{
  if (copymode) return;
  this->destroy_rows(memoryKK, rows);
}

/* ----------------------------------------------------------------------
   what runs on the host reads the host's atoms and slots: the coefficients
   and layouts (init), the guard (setup, reset_dt), a region's walls
------------------------------------------------------------------------- */

template <class DeviceType> void FixWallLudingKokkos<DeviceType>::init()
{
  atomKK->sync(Host, X_MASK | MASK_MASK | TYPE_MASK | RMASS_MASK);
  sync_rows();
  FixWallLuding::init();    // may free every slot (the blocks changed)
  rows_modified();

  d_model.copy(model, "wall/luding/kk");
}

template <class DeviceType> void FixWallLudingKokkos<DeviceType>::setup(int vflag)
{
  atomKK->sync(Host, X_MASK | MASK_MASK | TYPE_MASK | RMASS_MASK);
  FixWallLuding::setup(vflag);
}

template <class DeviceType> void FixWallLudingKokkos<DeviceType>::reset_dt()
{
  atomKK->sync(Host, MASK_MASK | TYPE_MASK | RMASS_MASK);
  FixWallLuding::reset_dt();
}

template <class DeviceType> void FixWallLudingKokkos<DeviceType>::host_post_force(int vflag)
{
  atomKK->sync(Host, datamask_read);
  sync_rows();
  FixWallLuding::post_force(vflag);
  rows_modified();
  atomKK->modified(Host, datamask_modify);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void FixWallLudingKokkos<DeviceType>::post_force(int vflag)
{
  if (wallstyle == REGION) return host_post_force(vflag);
  // the set-up force evaluation must not advance the history
  const bool advance = !update->setupflag;
  scheme.dt = update->dt;
  const FlatWalls walls = place_walls(advance);
  atomKK->sync(execution_space, datamask_read);
  this->k_rows.template sync<DeviceType>();
  model.dispatch([&](auto m) { eval_device<decltype(m)::value>(walls, advance); });
  this->k_rows.template modify<DeviceType>();
  atomKK->modified(execution_space, datamask_modify);
}

template <class DeviceType>
template <int MODES>
void FixWallLudingKokkos<DeviceType>::eval_device(const FlatWalls &walls, bool advance)
{
  auto x = atomKK->k_x.view<DeviceType>();
  auto v = atomKK->k_v.view<DeviceType>();
  auto omega = atomKK->k_omega.view<DeviceType>();
  auto f = atomKK->k_f.view<DeviceType>();
  auto torque = atomKK->k_torque.view<DeviceType>();
  auto radius = atomKK->k_radius.view<DeviceType>();
  auto type = atomKK->k_type.view<DeviceType>();
  auto mask = atomKK->k_mask.view<DeviceType>();
  auto slot_rows = this->k_rows.template view<DeviceType>();
  auto type_coeffs = d_model.coeffs;
  auto modes_of = d_model.modes;
  const Scheme s = scheme;
  const int n = nslot, bit = groupbit;

  double fx = 0.0, fy = 0.0, fz = 0.0, normal = 0.0, contacts = 0.0, deep = 0.0, deepest = 0.0, full = 0.0;
  Kokkos::parallel_reduce(
      Kokkos::RangePolicy<DeviceType>(0, atom->nlocal),
      KOKKOS_LAMBDA(const int i, double &sfx, double &sfy, double &sfz, double &snormal, double &scontacts, double &sdeep,
                    double &sdeepest, double &sfull) {
        if (!(mask[i] & bit)) return;
        const double xi[3] = {x(i, 0), x(i, 1), x(i, 2)};
        WallHit hits[2];
        const int nhits = flat_hits(walls, xi, radius[i], hits);
        double *slots_i = &slot_rows(i, 0);
        bool held = false;    // a slot still holds a contact: it may end now
        for (int k = 0; k < n; k++) held |= slots_i[k * WALL_SLOT] != 0.0;
        if (nhits == 0 && !held) return;
        const double vi[3] = {v(i, 0), v(i, 1), v(i, 2)}, wi[3] = {omega(i, 0), omega(i, 1), omega(i, 2)};
        double fi[3] = {0.0, 0.0, 0.0}, ti[3] = {0.0, 0.0, 0.0};
        WallTally tally{{0.0, 0.0, 0.0}, 0.0, 0, 0, 0.0, false};
        wall_contacts<MODES>(modes_of(type[i]), type_coeffs(type[i]), hits, nhits, slots_i, n, vi, wi, radius[i], s,
                             advance, fi, ti, tally);
        for (int d = 0; d < 3; d++) {
          f(i, d) += fi[d];
          torque(i, d) += ti[d];
        }
        sfx += tally.force[0];
        sfy += tally.force[1];
        sfz += tally.force[2];
        snormal += tally.normal;
        scontacts += tally.contacts;
        sdeep += tally.deep;
        if (tally.deepest > sdeepest) sdeepest = tally.deepest;
        if (tally.full) sfull += 1.0;
      },
      fx, fy, fz, normal, contacts, deep, Kokkos::Max<double>(deepest), full);
  if (full > 0.0) error->one(FLERR, "fix wall/luding/kk: no free contact slot for {} atoms", full);
  tally_walls(WallTally{{fx, fy, fz}, normal, static_cast<int>(contacts), static_cast<int>(deep), deepest, false});
}

template <class DeviceType> void FixWallLudingKokkos<DeviceType>::grow_arrays(int nmax)
{
  this->grow_rows(memoryKK, rows, nmax, width);
}

namespace LAMMPS_NS {
template class FixWallLudingKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class FixWallLudingKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
