/* -*- c++ -*- ----------------------------------------------------------
   pair_style luding/omp: pair_style luding threaded with OpenMP
   (LAMMPS' OPENMP package).  Same kernel, same forces.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_LUDING_OMP_H
#define LMP_PAIR_LUDING_OMP_H

#include "pair_luding.h"
#include "thr_omp.h"

namespace LAMMPS_NS {

class PairLudingOMP : public PairLuding, public ThrOMP {
 public:
  PairLudingOMP(class LAMMPS *);

  void compute(int, int) override;
  double memory_usage() override;

 private:
  struct ThreadSink;
};

}    // namespace LAMMPS_NS

#endif
