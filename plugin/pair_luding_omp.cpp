/* ----------------------------------------------------------------------
   pair_style luding/omp: each thread takes a share of the owned atoms and
   accumulates forces, torques, energy and virial in its own arrays, which
   ThrOMP reduces.  Each contact's history belongs to one atom i and so to
   one thread.
------------------------------------------------------------------------- */

#include "pair_luding_omp.h"

#include "comm.h"
#include "suffix.h"

#include "omp_compat.h"

using namespace LAMMPS_NS;

struct PairLudingOMP::ThreadSink {
  PairLudingOMP *pair;
  ThrData *thr;
  bigint overlaps = 0;
  double worst = 0.0;
  void tally(int i, int j, int nlocal, int newton_pair, double energy, const double *fc,
             const double *del)
  {
    pair->ev_tally_xyz_thr(pair, i, j, nlocal, newton_pair, energy, 0.0, fc[0], fc[1], fc[2],
                           del[0], del[1], del[2], thr);
  }
  void add_virial(const double *v)
  {
    // the weights are applied: hand it over as one pair owned here (newton on)
    pair->v_tally_thr(pair, 0, 0, 1, 1, v, thr);
  }
  void overlap(double ratio)
  {
    overlaps++;
    worst = MAX(worst, ratio);
  }
};

PairLudingOMP::PairLudingOMP(LAMMPS *lmp) : PairLuding(lmp), ThrOMP(lmp, THR_PAIR)
{
  suffix_flag |= Suffix::OMP;
  respa_enable = 0;
}

void PairLudingOMP::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  const int nall = atom->nlocal + atom->nghost;
  const int nthreads = comm->nthreads;
  const int inum = list->inum;

#if defined(_OPENMP)
#pragma omp parallel LMP_DEFAULT_NONE LMP_SHARED(eflag, vflag)
#endif
  {
    int ifrom, ito, tid;
    loop_setup_thr(ifrom, ito, tid, inum, nthreads);
    ThrData *thr = fix->get_thr(tid);
    thr->timer(Timer::START);
    ev_setup_thr(eflag, vflag, nall, eatom, vatom, nullptr, thr);

    ThreadSink sink{this, thr};
    eval_range(ifrom, ito, thr->get_f(), thr->get_torque(), sink);
#if defined(_OPENMP)
#pragma omp critical
#endif
    report_overlap(sink.overlaps, sink.worst);

    thr->timer(Timer::PAIR);
    reduce_thr(this, eflag, vflag, thr);
  }
}

double PairLudingOMP::memory_usage()
{
  return PairLuding::memory_usage() + memory_usage_thr();
}
