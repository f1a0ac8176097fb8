/* ----------------------------------------------------------------------
   fix NEIGH_HISTORY/LUDING/KK: restart files read into the Kokkos arrays
------------------------------------------------------------------------- */

#include "fix_neigh_history_luding_kokkos.h"

#include "atom.h"
#include "neigh_list_kokkos.h"
#include "pair.h"

#include <cstring>

using namespace LAMMPS_NS;

// the partner arrays as wide as the most contacts any owned atom has on any rank (those in
// touch in its own list and those where it is the j of an owned atom's), grown here through
// grow_arrays() (which refreshes the device views) before the base class copies the contacts
// into them
template <class DeviceType> void FixNeighHistoryLudingKokkos<DeviceType>::pre_exchange()
{
  auto *list = static_cast<NeighListKokkos<DeviceType> *>(this->pair->list);
  const int owned = this->nlocal_neigh;
  if (static_cast<int>(d_partners.extent(0)) < owned)
    d_partners = Kokkos::View<int *, DeviceType>("neigh_history/luding:partners", this->atom->nmax);
  Kokkos::deep_copy(d_partners, 0);
  this->k_firstflag.template sync<DeviceType>();
  const auto touch = this->k_firstflag.template view<DeviceType>();
  const auto ilist = list->d_ilist;
  const auto numneigh = list->d_numneigh;
  const auto neighbors = list->d_neighbors;
  const auto partners = d_partners;
  Kokkos::parallel_for(
      Kokkos::RangePolicy<DeviceType>(0, list->inum), KOKKOS_LAMBDA(const int ii) {
        const int i = ilist(ii);
        for (int jj = 0; jj < numneigh(i); jj++) {
          if (!touch(i, jj)) continue;
          Kokkos::atomic_inc(&partners(i));
          const int j = neighbors(i, jj) & NEIGHMASK;
          if (j < owned) Kokkos::atomic_inc(&partners(j));
        }
      });
  int most = 0;
  Kokkos::parallel_reduce(
      Kokkos::RangePolicy<DeviceType>(0, owned),
      KOKKOS_LAMBDA(const int i, int &m) { m = (partners(i) > m) ? partners(i) : m; }, Kokkos::Max<int>(most));
  // as wide on every rank: an atom that arrives brings its partners, and the base class's
  // unpack_exchange writes them without a check
  int widest = 0;
  MPI_Allreduce(&most, &widest, 1, MPI_INT, MPI_MAX, this->world);
  if (widest > this->maxpartner) {
    this->maxpartner = widest;
    this->grow_arrays(this->atom->nmax);
  }
  FixNeighHistoryKokkos<DeviceType>::pre_exchange();
}

// the record of atom i as FixNeighHistory writes it, from host rows that hold the device's values
// (copy_arrays of an atom onto itself syncs the host first: the Kokkos arrays are the fix's own)
template <class DeviceType> int FixNeighHistoryLudingKokkos<DeviceType>::pack_restart(int i, double *buf)
{
  this->copy_arrays(i, i, 0);
  return FixNeighHistory::pack_restart(i, buf);
}

// the partner list of atom nlocal from its restart record (what FixNeighHistory::pack_restart
// wrote: the record's length, the count, then per partner its tag and dnum values), written
// through the host rows of the Kokkos arrays and marked as changed on the host
template <class DeviceType> void FixNeighHistoryLudingKokkos<DeviceType>::unpack_restart(int nlocal, int nth)
{
  double **extra = this->atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  const int n = static_cast<int>(extra[nlocal][m++]);
  if (n > this->maxpartner) {
    this->maxpartner = n;
    this->grow_arrays(this->atom->nmax);
  }
  this->npartner[nlocal] = n;
  for (int p = 0; p < n; p++) {
    this->partner[nlocal][p] = static_cast<tagint>(ubuf(extra[nlocal][m++]).i);
    memcpy(&this->valuepartner[nlocal][this->dnum * p], &extra[nlocal][m], this->dnum * sizeof(double));
    m += this->dnum;
  }
  // its copy onto itself flags the host arrays as changed: the device takes them at the next sync
  this->copy_arrays(nlocal, nlocal, 0);
}

namespace LAMMPS_NS {
template class FixNeighHistoryLudingKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class FixNeighHistoryLudingKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
