/* -*- c++ -*- ----------------------------------------------------------
   pair_style luding/kk: pair_style luding through LAMMPS' KOKKOS package.
   The same per-contact kernel (luding_contact.h, device functions in this
   build), its history in fix NEIGH_HISTORY/KK; settings, coefficients, the
   time-step guard and restarts are pair_style luding's.  See docs/pair_luding.rst.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_LUDING_KOKKOS_H
#define LMP_PAIR_LUDING_KOKKOS_H

#include "kokkos_type.h"
#include "luding_model_kokkos.h"
#include "pair_kokkos.h"
#include "pair_luding.h"

namespace LAMMPS_NS {

template <class DeviceType> class FixNeighHistoryKokkos;

// NEIGHFLAG: HALF or HALFTHREAD; EVFLAG: tally energy and virial; ADVANCE: advance the history
// (not in a run's set-up); MODES: one mode set's kernel, or MIXED (each pair's)
template <int NEIGHFLAG, int EVFLAG, int ADVANCE, int MODES> struct TagPairLudingCompute {};

template <class DeviceType> class PairLudingKokkos : public PairLuding {
 public:
  typedef DeviceType device_type;
  typedef ArrayTypes<DeviceType> AT;
  typedef EV_FLOAT value_type;

  PairLudingKokkos(class LAMMPS *);
  ~PairLudingKokkos() override;
  void compute(int, int) override;
  void init_style() override;
  void setup() override;
  void finish() override;

  template <int NEIGHFLAG, int EVFLAG, int ADVANCE, int MODES>
  KOKKOS_INLINE_FUNCTION void operator()(TagPairLudingCompute<NEIGHFLAG, EVFLAG, ADVANCE, MODES>,
                                         const int, EV_FLOAT &) const;
  template <int NEIGHFLAG, int EVFLAG, int ADVANCE, int MODES>
  KOKKOS_INLINE_FUNCTION void operator()(TagPairLudingCompute<NEIGHFLAG, EVFLAG, ADVANCE, MODES>,
                                         const int) const;

 protected:
  std::string history_fix_style() const override;
  bool stored_history(int a, int b, double *record) override;

  typename AT::t_x_array_randomread x;
  typename AT::t_v_array_randomread v;
  typename AT::t_v_array_randomread omega;
  typename AT::t_f_array f;
  typename AT::t_f_array torque;
  typename AT::t_int_1d_randomread type;
  typename AT::t_tagint_1d_randomread tag;
  typename AT::t_float_1d_randomread radius;

  DAT::tdual_efloat_1d k_eatom;
  DAT::tdual_virial_array k_vatom;
  typename AT::t_efloat_1d d_eatom;
  typename AT::t_virial_array d_vatom;

  typename AT::t_neighbors_2d d_neighbors;
  typename AT::t_int_1d_randomread d_ilist;
  typename AT::t_int_1d_randomread d_numneigh;
  typename AT::t_int_2d d_firsttouch;
  typename AT::t_float_2d d_firsthistory;

  // each type pair's coefficients and modes, (ntypes+1)^2, copied at init
  Luding::DeviceModel<DeviceType> d_model;
  // contacts deeper than the smaller radius this step: count and the deepest delta/a_min
  Kokkos::View<double[2], DeviceType> d_overlap;
  typename Kokkos::View<double[2], DeviceType>::HostMirror h_overlap;    // made once: read every step

  Luding::Scheme scheme;
  int ntp1, nh, nlocal, newton_pair, neighflag;
  int eflag_atom_kk, vflag_atom_kk, vflag_global_kk, eflag_global_kk;

  FixNeighHistoryKokkos<DeviceType> *fix_historyKK;

  // single()'s host copy of the neighbor list, taken once per force evaluation it reads
  // (the history's DualView is synced to the host instead)
  typename AT::t_neighbors_2d::HostMirror h_neighbors;
  typename AT::t_int_1d::HostMirror h_numneigh;
  bigint evaluations = 0, host_copy_of = -1;

  template <int NEIGHFLAG, int EVFLAG, int ADVANCE, int MODES> void launch(int inum, EV_FLOAT &ev);
  template <int NEIGHFLAG, int EVFLAG, int ADVANCE> void launch_modes(int inum, EV_FLOAT &ev);

  template <int NEIGHFLAG, int EVFLAG, int ADVANCE, int M>
  KOKKOS_FORCEINLINE_FUNCTION void one_contact(int i, int j, int jj, const double *del, double rsq, const double *vi,
                                          const double *wi, double *fi, double *ti, EV_FLOAT &ev) const;
  template <int NEIGHFLAG>
  KOKKOS_INLINE_FUNCTION void tally(EV_FLOAT &ev, int i, int j, double energy, const double *fc,
                                    const double *del) const;
};

}    // namespace LAMMPS_NS

#endif
