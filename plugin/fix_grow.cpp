/* ----------------------------------------------------------------------
   fix grow: placeholder until its implementation lands; refuses to run
------------------------------------------------------------------------- */

#include "fix_grow.h"

#include "error.h"

using namespace LAMMPS_NS;

FixGrow::FixGrow(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  error->all(FLERR, "Fix grow is not implemented yet in this version of the luding plugin");
}

int FixGrow::setmask()
{
  return 0;
}
