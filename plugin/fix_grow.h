/* -*- c++ -*- ----------------------------------------------------------
   fix grow: exponential growth of particle radii at fixed material density
   (da/dt = g_r a) in a periodic box.  See docs/fix_grow.md.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_GROW_H
#define LMP_FIX_GROW_H

#include "fix.h"

namespace LAMMPS_NS {

class FixGrow : public Fix {
 public:
  FixGrow(class LAMMPS *, int, char **);
  int setmask() override;
};

}    // namespace LAMMPS_NS

#endif
