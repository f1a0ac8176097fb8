/* -*- c++ -*- ----------------------------------------------------------
   pair_style luding: Luding's elasto-plastic adhesive contact law with
   sliding, rolling and torsion resistance (Granular Matter 10, 235, 2008).
   See docs/pair_luding.rst.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_LUDING_H
#define LMP_PAIR_LUDING_H

#include "luding_clients.h"
#include "luding_model.h"
#include "atom.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "neigh_list.h"
#include "pair.h"
#include "update.h"

#include <array>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class PairLuding : public Pair, public Luding::TimestepGuarded, public Luding::ContactClock {
 public:
  PairLuding(class LAMMPS *);
  ~PairLuding() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void setup() override;
  void finish() override;
  void reset_dt() override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void transfer_history(double *, double *, int, int) override;
  double memory_usage() override;

  // re-check the time step against the current particle masses; fixes that
  // change sizes or masses call this (collective)
  void check_timestep() override;
  // shortest duration of a normal contact (Eq. 3 of the paper with k2 and the
  // smallest masses present), for time steps that follow the particle sizes
  double contact_time() override;

  // "luding/model": the model (fix wall/luding ... pair takes each type's blocks and the options)
  void *extract(const char *name, int &dim) override;

 protected:
  // Each type pair has its own modes (Luding::Mode bits of its blocks).  One history record
  // serves all: as wide as the union of all pairs' modes (model.layout_modes); a pair uses its
  // first history_size(its modes) slots, laid out by its own modes, and never the rest.
  Luding::Model model;
  double *maxrad;                        // largest radius a type can reach
  std::vector<double> minrad;            // smallest radius of a type present (infinite: none)
  std::vector<char> plastic_warned;      // type pairs whose plastic limit was found too deep
  class FixNeighHistory *fix_history;
  std::string history_id;

  bool initialized_since_setup;     // init_style ran after the last run's set-up (write_restart's init)
  bool had_setup;                   // a run (or run 0) has set up: contacts may hold histories

  const Luding::Coeffs &coeff_of(int itype, int jtype) const { return model.coeffs[model.kind(itype, jtype)]; }

  // the style of its history fix (pair_style luding/kk: the Kokkos one)
  virtual std::string history_fix_style() const { return "NEIGH_HISTORY"; }
  // single(): the history a holds for contact (a,b), as a sees it; false if none
  virtual bool stored_history(int a, int b, double *record);
  // the owned atom whose list holds a's contacts (a, or a ghost's owner on this rank; -1: none), and
  // whether that list's neighbor k is b's image at a's separation from b
  int list_owner(int a) const;
  bool same_partner(int owner, int k, int a, int b) const;

  void allocate();
  void set_max_radii();
  void warn_deep_plastic_limit(int, int);

  int size_history;    // doubles of history per contact
  void set_pair_modes();

  struct SerialSink;

  // what a step tallies besides forces: nothing, energy and virial as LAMMPS asks
  // (ev_tally), or only the global virial (a pressure without energy: a barostat's
  // or a servo's steps), summed here and handed over once
  enum Tally { NO_TALLY = 0, EV_TALLY = 1, GLOBAL_VIRIAL = 2 };
  int tally_mode() const
  {
    if (!evflag) return NO_TALLY;
    return (eflag_either || vflag_atom || cvflag_atom) ? EV_TALLY : GLOBAL_VIRIAL;
  }

  // loop over the neighbors of ilist[iifrom..iito): forces into f and torque,
  // energy, virial and overlap reports into sink (serial or per thread), with the
  // kernel of MODES, or (MIXED) each set of contacts with its pairs' modes
  template <int MODES, int TALLY, class Sink>
  void eval(int iifrom, int iito, double **f, double **torque, Sink &sink);
  // eval with the tally this step needs and the kernel(s) of the pairs' modes
  template <class Sink> void eval_range(int iifrom, int iito, double **f, double **torque, Sink &sink);
  // a mixture's contacts in touch this step, by their pair's modes (one store per thread)
  struct PendingContact {
    int i, j;
    double *history;
  };
  using PendingSets = std::array<std::vector<PendingContact>, (Luding::SLIDE | Luding::ROLL | Luding::TWIST) + 1>;
  static PendingSets &pending_contacts()
  {
    thread_local PendingSets pending;
    return pending;
  }
  void report_overlap(bigint count, double worst);
};

/* ---------------------------------------------------------------------- */

template <class Sink>
void PairLuding::eval_range(int iifrom, int iito, double **f, double **torque, Sink &sink)
{
  const int tally = tally_mode();
  auto run = [&](auto m) {
    constexpr int MODES = decltype(m)::value;
    if (tally == EV_TALLY) eval<MODES, EV_TALLY>(iifrom, iito, f, torque, sink);
    else if (tally == GLOBAL_VIRIAL) eval<MODES, GLOBAL_VIRIAL>(iifrom, iito, f, torque, sink);
    else eval<MODES, NO_TALLY>(iifrom, iito, f, torque, sink);
  };
  // one mode set (the common case) is one kernel for the whole loop, as if it were the only one
  model.dispatch(run);
}

/* ---------------------------------------------------------------------- */

template <int MODES, int TALLY, class Sink>
void PairLuding::eval(int iifrom, int iito, double **f, double **torque, Sink &sink)
{
  double vir[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const Luding::Scheme scheme{update->dt, model.options.spring_first, model.options.coulomb_net};
  // the set-up force evaluation must not advance the history
  const bool advance = !update->setupflag;
  // the record of every pair (a pair uses its first slots); one mode set's is known at compile time
  const int nh = (MODES == Luding::MIXED) ? size_history : Luding::history_size(MODES);
  constexpr int NH_MAX = Luding::history_size(Luding::SLIDE | Luding::ROLL | Luding::TWIST);
  const int ntp1 = atom->ntypes + 1;

  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  constexpr int OUTPUT = (TALLY == EV_TALLY) ? Luding::ENERGY : Luding::FORCES;

  // one contact in touch with the kernel of modes M: forces, torques, tallies
  auto evaluate = [&](auto modes_c, int i, int j, double *history, const double *del, double rsq) LUDING_LAMBDA_INLINE {
    constexpr int M = decltype(modes_c)::value;
    double scratch[NH_MAX];
    if (!advance) {
      for (int k = 0; k < nh; k++) scratch[k] = history[k];
      history = scratch;
    }
    const double radi = radius[i];
    const Luding::Touch touch_ij = Luding::sphere_touch(del, rsq, radi, radius[j]);
    const Luding::Motion motion{v[i], v[j], omega[i], omega[j]};
    double fc[3], ti[3], tj[3];
    Luding::Report report;
    Luding::contact<M, OUTPUT>(model.coeffs[type[i] * ntp1 + type[j]], touch_ij, motion, history, scheme, fc, ti, tj,
                               report);
    for (int d = 0; d < 3; d++) {
      f[i][d] += fc[d];
      torque[i][d] += ti[d];
    }
    if (newton_pair || j < nlocal)
      for (int d = 0; d < 3; d++) {
        f[j][d] -= fc[d];
        torque[j][d] += tj[d];
      }
    const double amin = (radi < radius[j]) ? radi : radius[j];
    if (report.delta > amin) sink.overlap(report.delta / amin);
    if (TALLY == EV_TALLY) sink.tally(i, j, nlocal, newton_pair, report.energy, fc, del);
    if (TALLY == GLOBAL_VIRIAL) {
      // as ev_tally: a pair with a ghost j counts half on each of its two ranks without newton
      const double w = (newton_pair || j < nlocal) ? 1.0 : 0.5;
      vir[0] += w * del[0] * fc[0];
      vir[1] += w * del[1] * fc[1];
      vir[2] += w * del[2] * fc[2];
      vir[3] += w * del[0] * fc[1];
      vir[4] += w * del[0] * fc[2];
      vir[5] += w * del[1] * fc[2];
    }
  };

  // A mixture gathers its contacts in touch by their pair's modes, then runs each set with its
  // own kernel: a kernel chosen per contact inside the loop costs a mispredicted branch each
  // (bench/mixture.py: no faster than every pair with all four modes)
  PendingSets *pending = nullptr;    // taken once: a thread-local look-up per contact is not free
  if constexpr (MODES == Luding::MIXED) {
    pending = &pending_contacts();
    for (auto &set : *pending) set.clear();
  }

  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const double radi = radius[i];
    const int *jlist = firstneigh[i];
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];

    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double del[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
      const double radsum = radi + radius[j];
      double *history = &allhistory[nh * jj];

      if (rsq >= radsum * radsum) {
        // a contact that ends keeps no memory (pairs that never touched hold zeros)
        if (touch[jj]) {
          touch[jj] = 0;
          for (int k = 0; k < nh; k++) history[k] = 0.0;
        }
        continue;
      }
      touch[jj] = 1;
      if constexpr (MODES == Luding::MIXED) (*pending)[model.modes[itype * ntp1 + type[j]]].push_back({i, j, history});
      else evaluate(std::integral_constant<int, MODES>(), i, j, history, del, rsq);
    }
  }

  if constexpr (MODES == Luding::MIXED) {
    for (int modes = 0; modes < static_cast<int>(pending->size()); modes++) {
      if ((*pending)[modes].empty()) continue;
      Luding::with_modes(modes, [&](auto m) {
        for (const PendingContact &c : (*pending)[modes]) {
          const double del[3] = {x[c.i][0] - x[c.j][0], x[c.i][1] - x[c.j][1], x[c.i][2] - x[c.j][2]};
          evaluate(m, c.i, c.j, c.history, del, del[0] * del[0] + del[1] * del[1] + del[2] * del[2]);
        }
      });
    }
  }
  if (TALLY == GLOBAL_VIRIAL) sink.add_virial(vir);
}

}    // namespace LAMMPS_NS

#endif
