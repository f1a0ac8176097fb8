/* -*- c++ -*- ----------------------------------------------------------
   fix NEIGH_HISTORY/LUDING/KK: the contact-history fix of pair_style
   luding/kk.  LAMMPS' NEIGH_HISTORY/KK with restart files read back: the
   base class's unpack_restart() points the partner rows at page memory,
   which the Kokkos arrays never see (LAMMPS 4 Feb 2025), so a restarted
   kk run lost every contact's springs; and the records written from the
   host rows once they hold the device's values.  Created by the pair style.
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
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
};

}    // namespace LAMMPS_NS

#endif
