/* -*- c++ -*- ----------------------------------------------------------
   fix NEIGH_HISTORY/LUDING/KK: the contact-history fix of pair_style
   luding/kk.  LAMMPS' NEIGH_HISTORY/KK with restart files read back: the
   base class's unpack_restart() points the partner rows at page memory,
   which the Kokkos arrays never see (LAMMPS 4 Feb 2025), so a restarted
   kk run lost every contact's springs; and the records written from the
   host rows once they hold the device's values; and its partner arrays
   sized before its pre_exchange() fills them: the base class grows them
   there but goes on writing to the old ones (its device views are not
   refreshed), so an atom with more contacts than any before (9 and up)
   scrambled the records of its neighbours; and as wide on every rank (an
   atom that changed rank wrote its partners past the end of narrower
   arrays).  Created by the pair style.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_NEIGH_HISTORY_LUDING_KOKKOS_H
#define LMP_FIX_NEIGH_HISTORY_LUDING_KOKKOS_H

#include "fix_neigh_history_kokkos.h"

namespace LAMMPS_NS {

template <class DeviceType> class FixNeighHistoryLudingKokkos : public FixNeighHistoryKokkos<DeviceType> {
 public:
  FixNeighHistoryLudingKokkos(class LAMMPS *lmp, int narg, char **arg) :
      FixNeighHistoryKokkos<DeviceType>(lmp, narg, arg)
  {
  }
  void pre_exchange() override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;

 private:
  Kokkos::View<int *, DeviceType> d_partners;    // per owned atom: its contacts, either list's
};

}    // namespace LAMMPS_NS

#endif
