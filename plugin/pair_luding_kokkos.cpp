/* ----------------------------------------------------------------------
   pair_style luding/kk: pair_style luding's per-contact kernel in a Kokkos
   parallel loop over the half neighbor list (one thread per particle i;
   forces on j atomically where threads share them).  See docs/pair_luding.rst.
------------------------------------------------------------------------- */

#include "pair_luding_kokkos.h"

#include "atom_kokkos.h"
#include "atom_masks.h"
#include "error.h"
#include "fix_neigh_history_kokkos.h"
#include "force.h"
#include "kokkos.h"
#include "memory_kokkos.h"
#include "neigh_list_kokkos.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace Luding;

namespace {
// Fix NEIGH_HISTORY/KK hands a contact's record from i's list to j's negated, right only for the
// sliding spring (antisymmetric under i <-> j); delta_max and the rolling and torsion springs are
// the same seen from either side, so they are stored negated when j has the smaller tag: the
// handover's negation then flips them with the side, and they read back
KOKKOS_INLINE_FUNCTION constexpr bool signed_by_tags(int modes, int slot)
{
  return !((modes & SLIDE) && slot >= slide_slot(modes) && slot < slide_slot(modes) + 3);
}
}    // namespace

template <class DeviceType>
PairLudingKokkos<DeviceType>::PairLudingKokkos(LAMMPS *lmp) :
    PairLuding(lmp), d_overlap("luding/kk:overlap"), h_overlap(Kokkos::create_mirror_view(d_overlap)),
    fix_historyKK(nullptr)
{
  kokkosable = 1;
  atomKK = (AtomKokkos *) atom;
  execution_space = ExecutionSpaceFromDevice<DeviceType>::space;
  datamask_read = X_MASK | V_MASK | OMEGA_MASK | F_MASK | TORQUE_MASK | TYPE_MASK | TAG_MASK | RADIUS_MASK | RMASS_MASK;
  datamask_modify = F_MASK | TORQUE_MASK;
}

template <class DeviceType> PairLudingKokkos<DeviceType>::~PairLudingKokkos()
{
  if (copymode) return;
  memoryKK->destroy_kokkos(k_eatom, eatom);
  memoryKK->destroy_kokkos(k_vatom, vatom);
  eatom = nullptr;
  vatom = nullptr;
}

template <class DeviceType> std::string PairLudingKokkos<DeviceType>::history_fix_style() const
{
  return execution_space == Device ? "NEIGH_HISTORY/LUDING/KK/DEVICE" : "NEIGH_HISTORY/LUDING/KK/HOST";
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void PairLudingKokkos<DeviceType>::init_style()
{
  // fix NEIGH_HISTORY/KK hands histories between ranks only without newton
  if (force->newton_pair)
    error->all(FLERR, "Pair luding/kk requires newton off (its history fix, NEIGH_HISTORY/KK, needs it): "
               "newton off, or package kokkos newton off");
  // the guard's radii and masses are read on the host
  atomKK->sync(Host, RMASS_MASK | RADIUS_MASK | TYPE_MASK | MASK_MASK);
  PairLuding::init_style();
  fix_historyKK = dynamic_cast<FixNeighHistoryKokkos<DeviceType> *>(fix_history);
  if (!fix_historyKK) error->all(FLERR, "Pair luding/kk: its history fix {} is not a Kokkos one", history_id);

  neighflag = lmp->kokkos->neighflag;
  if (neighflag != HALF && neighflag != HALFTHREAD)
    error->all(FLERR, "Pair luding/kk needs a half neighbor list: package kokkos neigh half");
  auto request = neighbor->find_request(this);
  request->set_kokkos_host(std::is_same_v<DeviceType, LMPHostType> && !std::is_same_v<DeviceType, LMPDeviceType>);
  request->set_kokkos_device(std::is_same_v<DeviceType, LMPDeviceType>);

  // the type pairs' coefficients and modes, on the device for the run
  d_model.copy(model, "luding/kk");
}

// the guard and the end-of-run report read the host's masses, radii and types
template <class DeviceType> void PairLudingKokkos<DeviceType>::setup()
{
  atomKK->sync(Host, RMASS_MASK | RADIUS_MASK | TYPE_MASK | MASK_MASK);
  PairLuding::setup();
}

template <class DeviceType> void PairLudingKokkos<DeviceType>::finish()
{
  atomKK->sync(Host, RMASS_MASK | RADIUS_MASK | TYPE_MASK | MASK_MASK);
  PairLuding::finish();
}

/* ---------------------------------------------------------------------- */

template <class DeviceType> void PairLudingKokkos<DeviceType>::compute(int eflag_in, int vflag_in)
{
  copymode = 1;
  ev_init(eflag_in, vflag_in, 0);
  eflag_atom_kk = eflag_atom;
  vflag_atom_kk = vflag_atom;
  eflag_global_kk = eflag_global;
  vflag_global_kk = vflag_global;

  if (eflag_atom) {
    memoryKK->destroy_kokkos(k_eatom, eatom);
    memoryKK->create_kokkos(k_eatom, eatom, maxeatom, "pair:eatom");
    d_eatom = k_eatom.view<DeviceType>();
  }
  if (vflag_atom) {
    memoryKK->destroy_kokkos(k_vatom, vatom);
    memoryKK->create_kokkos(k_vatom, vatom, maxvatom, "pair:vatom");
    d_vatom = k_vatom.view<DeviceType>();
  }

  atomKK->sync(execution_space, datamask_read);
  atomKK->modified(execution_space, datamask_modify);
  x = atomKK->k_x.view<DeviceType>();
  v = atomKK->k_v.view<DeviceType>();
  omega = atomKK->k_omega.view<DeviceType>();
  f = atomKK->k_f.view<DeviceType>();
  torque = atomKK->k_torque.view<DeviceType>();
  type = atomKK->k_type.view<DeviceType>();
  tag = atomKK->k_tag.view<DeviceType>();
  radius = atomKK->k_radius.view<DeviceType>();
  nlocal = atom->nlocal;
  newton_pair = force->newton_pair;
  ntp1 = atom->ntypes + 1;
  nh = size_history;
  scheme = Scheme{update->dt, model.options.spring_first, model.options.coulomb_net};

  auto *k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
  d_numneigh = k_list->d_numneigh;
  d_neighbors = k_list->d_neighbors;
  d_ilist = k_list->d_ilist;
  fix_historyKK->k_firstflag.template sync<DeviceType>();
  fix_historyKK->k_firstvalue.template sync<DeviceType>();
  d_firsttouch = fix_historyKK->k_firstflag.template view<DeviceType>();
  d_firsthistory = fix_historyKK->k_firstvalue.template view<DeviceType>();
  Kokkos::deep_copy(d_overlap, 0.0);

  // the set-up force evaluation must not advance the history
  EV_FLOAT ev;
  const int inum = list->inum;
  const bool advance = !update->setupflag;
  if (neighflag == HALF) {
    if (evflag) advance ? launch_modes<HALF, 1, 1>(inum, ev) : launch_modes<HALF, 1, 0>(inum, ev);
    else advance ? launch_modes<HALF, 0, 1>(inum, ev) : launch_modes<HALF, 0, 0>(inum, ev);
  } else {
    if (evflag) advance ? launch_modes<HALFTHREAD, 1, 1>(inum, ev) : launch_modes<HALFTHREAD, 1, 0>(inum, ev);
    else advance ? launch_modes<HALFTHREAD, 0, 1>(inum, ev) : launch_modes<HALFTHREAD, 0, 0>(inum, ev);
  }
  fix_historyKK->k_firstflag.template modify<DeviceType>();
  fix_historyKK->k_firstvalue.template modify<DeviceType>();

  if (eflag_global) eng_vdwl += ev.evdwl;
  if (vflag_global)
    for (int k = 0; k < 6; k++) virial[k] += ev.v[k];
  if (eflag_atom) {
    k_eatom.template modify<DeviceType>();
    k_eatom.template sync<LMPHostType>();
  }
  if (vflag_atom) {
    k_vatom.template modify<DeviceType>();
    k_vatom.template sync<LMPHostType>();
  }
  Kokkos::deep_copy(h_overlap, d_overlap);
  report_overlap(static_cast<bigint>(h_overlap(0)), h_overlap(1));
  evaluations++;
  copymode = 0;
}

/* ----------------------------------------------------------------------
   single()'s history of contact (a,b) as a sees it: from host copies of the
   list and the history (made at most once per force evaluation: compute
   pair/local calls single() for every pair), its symmetric slots signed back
------------------------------------------------------------------------- */

template <class DeviceType> bool PairLudingKokkos<DeviceType>::stored_history(int a, int b, double *record)
{
  const int owner = list_owner(a);
  if (owner < 0) return false;
  if (host_copy_of != evaluations) {
    auto *k_list = static_cast<NeighListKokkos<DeviceType> *>(list);
    h_neighbors = Kokkos::create_mirror_view(k_list->d_neighbors);
    h_numneigh = Kokkos::create_mirror_view(k_list->d_numneigh);
    Kokkos::deep_copy(h_neighbors, k_list->d_neighbors);
    Kokkos::deep_copy(h_numneigh, k_list->d_numneigh);
    fix_historyKK->k_firstvalue.sync_host();
    host_copy_of = evaluations;
  }
  const auto h_history = fix_historyKK->k_firstvalue.h_view;
  for (int jj = 0; jj < h_numneigh(owner); jj++) {
    if (!same_partner(owner, h_neighbors(owner, jj) & NEIGHMASK, a, b)) continue;
    const int modes = model.modes[model.kind(atom->type[a], atom->type[b])];
    const bool flip = atom->tag[a] > atom->tag[b];
    for (int k = 0; k < size_history; k++) {
      const double value = h_history(owner, size_history * jj + k);
      record[k] = (flip && signed_by_tags(modes, k)) ? -value : value;
    }
    return true;
  }
  return false;
}

// the kernel of the pairs' one mode set for the whole loop (any of the 8), or (a mixture) each pair's
template <class DeviceType>
template <int NEIGHFLAG, int EVFLAG, int ADVANCE>
void PairLudingKokkos<DeviceType>::launch_modes(int inum, EV_FLOAT &ev)
{
  model.dispatch([&](auto m) { launch<NEIGHFLAG, EVFLAG, ADVANCE, decltype(m)::value>(inum, ev); });
}

template <class DeviceType>
template <int NEIGHFLAG, int EVFLAG, int ADVANCE, int MODES>
void PairLudingKokkos<DeviceType>::launch(int inum, EV_FLOAT &ev)
{
  using Tag = TagPairLudingCompute<NEIGHFLAG, EVFLAG, ADVANCE, MODES>;
  if (EVFLAG) Kokkos::parallel_reduce(Kokkos::RangePolicy<DeviceType, Tag>(0, inum), *this, ev);
  else Kokkos::parallel_for(Kokkos::RangePolicy<DeviceType, Tag>(0, inum), *this);
}

/* ---------------------------------------------------------------------- */

template <class DeviceType>
template <int NEIGHFLAG, int EVFLAG, int ADVANCE, int MODES>
KOKKOS_INLINE_FUNCTION void PairLudingKokkos<DeviceType>::operator()(
    TagPairLudingCompute<NEIGHFLAG, EVFLAG, ADVANCE, MODES>, const int ii, EV_FLOAT &ev) const
{
  Kokkos::View<F_FLOAT *[3], typename DAT::t_f_array::array_layout, typename KKDevice<DeviceType>::value,
               Kokkos::MemoryTraits<AtomicF<NEIGHFLAG>::value>>
      a_f = f, a_torque = torque;
  const int i = d_ilist[ii];
  const double radi = radius[i];
  const double vi[3] = {v(i, 0), v(i, 1), v(i, 2)}, wi[3] = {omega(i, 0), omega(i, 1), omega(i, 2)};
  double fi[3] = {0.0, 0.0, 0.0}, ti[3] = {0.0, 0.0, 0.0};

  for (int jj = 0; jj < d_numneigh[i]; jj++) {
    const int j = d_neighbors(i, jj) & NEIGHMASK;
    const double del[3] = {x(i, 0) - x(j, 0), x(i, 1) - x(j, 1), x(i, 2) - x(j, 2)};
    const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
    const double radsum = radi + radius[j];
    if (rsq >= radsum * radsum) {
      // a contact that ends keeps no memory (pairs that never touched hold zeros)
      if (d_firsttouch(i, jj)) {
        d_firsttouch(i, jj) = 0;
        for (int k = 0; k < nh; k++) d_firsthistory(i, nh * jj + k) = 0.0;
      }
      continue;
    }
    d_firsttouch(i, jj) = 1;
    const int m = (MODES == MIXED) ? d_model.modes(type[i] * ntp1 + type[j]) : MODES;
    // resolved at compile time for one mode set
    with_modes(m, [&](auto mc) { one_contact<NEIGHFLAG, EVFLAG, ADVANCE, decltype(mc)::value>(i, j, jj, del, rsq, vi, wi, fi, ti, ev); });
  }
  for (int d = 0; d < 3; d++) {
    a_f(i, d) += fi[d];
    a_torque(i, d) += ti[d];
  }
}

template <class DeviceType>
template <int NEIGHFLAG, int EVFLAG, int ADVANCE, int MODES>
KOKKOS_INLINE_FUNCTION void PairLudingKokkos<DeviceType>::operator()(
    TagPairLudingCompute<NEIGHFLAG, EVFLAG, ADVANCE, MODES> tag, const int ii) const
{
  EV_FLOAT ev;
  this->operator()(tag, ii, ev);
}

// one contact in touch with the kernel of modes M: forces and torques (i's into fi, ti; j's
// atomically), deep overlaps, tallies
template <class DeviceType>
template <int NEIGHFLAG, int EVFLAG, int ADVANCE, int M>
KOKKOS_FORCEINLINE_FUNCTION void PairLudingKokkos<DeviceType>::one_contact(int i, int j, int jj, const double *del,
                                                                      double rsq, const double *vi, const double *wi,
                                                                      double *fi, double *ti, EV_FLOAT &ev) const
{
  Kokkos::View<F_FLOAT *[3], typename DAT::t_f_array::array_layout, typename KKDevice<DeviceType>::value,
               Kokkos::MemoryTraits<AtomicF<NEIGHFLAG>::value>>
      a_f = f, a_torque = torque;
  constexpr int NH = history_size(M);
  // the record's symmetric slots are signed by the tags (signed_by_tags).  A contiguous row
  // (LayoutRight: the host) is worked on in place; a strided one (LayoutLeft on GPUs), or one the
  // set-up must not advance, through a copy
  constexpr bool IN_PLACE = std::is_same_v<typename decltype(d_firsthistory)::array_layout, Kokkos::LayoutRight>;
  double copy[NH];
  const bool flip = tag[i] > tag[j];
  double *history = (IN_PLACE && ADVANCE) ? &d_firsthistory(i, nh * jj) : copy;
  if (history == copy)
    for (int k = 0; k < NH; k++) copy[k] = d_firsthistory(i, nh * jj + k);
  if (flip)
    for (int k = 0; k < NH; k++)
      if (signed_by_tags(M, k)) history[k] = -history[k];
  const double radi = radius[i], radj = radius[j];
  const Touch touch_ij = sphere_touch(del, rsq, radi, radj);
  const double vj[3] = {v(j, 0), v(j, 1), v(j, 2)}, wj[3] = {omega(j, 0), omega(j, 1), omega(j, 2)};
  const Motion motion{vi, vj, wi, wj};
  double fc[3], tci[3], tcj[3];
  Report report;
  contact<M, EVFLAG ? ENERGY : FORCES>(d_model.coeffs(type[i] * ntp1 + type[j]), touch_ij, motion, history, scheme, fc,
                                        tci, tcj, report);
  if (ADVANCE) {
    if (flip)
      for (int k = 0; k < NH; k++)
        if (signed_by_tags(M, k)) history[k] = -history[k];
    if (history == copy)
      for (int k = 0; k < NH; k++) d_firsthistory(i, nh * jj + k) = copy[k];
  }
  for (int d = 0; d < 3; d++) {
    fi[d] += fc[d];
    ti[d] += tci[d];
  }
  if (newton_pair || j < nlocal)
    for (int d = 0; d < 3; d++) {
      a_f(j, d) -= fc[d];
      a_torque(j, d) += tcj[d];
    }
  const double amin = (radi < radj) ? radi : radj;
  if (report.delta > amin) {
    Kokkos::atomic_add(&d_overlap(0), 1.0);
    Kokkos::atomic_max(&d_overlap(1), report.delta / amin);
  }
  if (EVFLAG) tally<NEIGHFLAG>(ev, i, j, report.energy, fc, del);
}

// energy and virial of one contact as Pair::ev_tally_xyz counts them: whole with newton on (or
// both atoms owned), half on each rank of a pair with a ghost without it
template <class DeviceType>
template <int NEIGHFLAG>
KOKKOS_INLINE_FUNCTION void PairLudingKokkos<DeviceType>::tally(EV_FLOAT &ev, int i, int j, double energy,
                                                                const double *fc, const double *del) const
{
  const bool newton = newton_pair;
  const double share = (newton || j < nlocal) ? 1.0 : 0.5;    // i is owned
  const double vir[6] = {del[0] * fc[0], del[1] * fc[1], del[2] * fc[2],
                         del[0] * fc[1], del[0] * fc[2], del[1] * fc[2]};
  if (eflag_global_kk) ev.evdwl += share * energy;
  if (vflag_global_kk)
    for (int k = 0; k < 6; k++) ev.v[k] += share * vir[k];
  if (eflag_atom_kk) {
    Kokkos::View<E_FLOAT *, typename DAT::t_efloat_1d::array_layout, typename KKDevice<DeviceType>::value,
                 Kokkos::MemoryTraits<AtomicF<NEIGHFLAG>::value>>
        a_eatom = d_eatom;
    a_eatom[i] += 0.5 * energy;
    if (newton || j < nlocal) a_eatom[j] += 0.5 * energy;
  }
  if (vflag_atom_kk) {
    Kokkos::View<F_FLOAT *[6], typename DAT::t_virial_array::array_layout, typename KKDevice<DeviceType>::value,
                 Kokkos::MemoryTraits<AtomicF<NEIGHFLAG>::value>>
        a_vatom = d_vatom;
    for (int k = 0; k < 6; k++) {
      a_vatom(i, k) += 0.5 * vir[k];
      if (newton || j < nlocal) a_vatom(j, k) += 0.5 * vir[k];
    }
  }
}

namespace LAMMPS_NS {
template class PairLudingKokkos<LMPDeviceType>;
#ifdef LMP_KOKKOS_GPU
template class PairLudingKokkos<LMPHostType>;
#endif
}    // namespace LAMMPS_NS
