/* ----------------------------------------------------------------------
   fix dt/contact: every N steps, dt = t_c / F with t_c the shortest normal
   contact duration of pair luding for the current masses (Eq. 3 of the
   seed).  Growing particles make contacts slower (t_c ~ a^{3/2} at fixed
   density and stiffness), so a fixed dt chosen for the start wastes steps.
------------------------------------------------------------------------- */

#include "fix_dt_contact.h"

#include "luding_coeffs.h"

#include "error.h"
#include "force.h"
#include "modify.h"
#include "output.h"
#include "pair.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
using namespace FixConst;

FixDtContact::FixDtContact(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), fraction(0.0), dtmax(0.0), pair(nullptr)
{
  if (narg < 4) utils::missing_cmd_args(FLERR, "fix dt/contact", error);
  fraction = Luding::number(lmp, "Fix dt/contact", "F", arg[3]);
  if (fraction < 10.0)
    error->all(FLERR, "Fix dt/contact: F = {} is too small: dt = t_c/F must resolve a contact, use "
               "F >= 10 (the paper's fixed dt is t_c/113 at the start)", arg[3]);
  nevery = 100;
  int iarg = 4;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix dt/contact " + key, error);
    if (key == "every") {
      nevery = Luding::integer(lmp, "Fix dt/contact", key, arg[iarg + 1]);
      if (nevery < 1) error->all(FLERR, "Fix dt/contact: every {} must be a positive integer", arg[iarg + 1]);
    } else if (key == "max") {
      dtmax = Luding::number(lmp, "Fix dt/contact", key, arg[iarg + 1]);
      if (dtmax <= 0.0) error->all(FLERR, "Fix dt/contact: max {} must be > 0", arg[iarg + 1]);
    } else {
      error->all(FLERR, "Fix dt/contact: unknown keyword {} (expected every or max)", key);
    }
    iarg += 2;
  }
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 0;
  time_depend = 1;
}

int FixDtContact::setmask()
{
  return END_OF_STEP;
}

void FixDtContact::init()
{
  pair = dynamic_cast<Luding::ContactClock *>(force->pair_match("^luding", 0));
  if (!pair) error->all(FLERR, "Fix dt/contact requires pair_style luding");
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix dt/contact does not support run_style respa");
  // before the set-up, so that the pair's time-step guard sees the new step
  reset_timestep();
}

void FixDtContact::end_of_step()
{
  reset_timestep();
}

double FixDtContact::compute_scalar()
{
  return update->dt;
}

/* ----------------------------------------------------------------------
   as fix dt/reset does: tell every class that caches dt
------------------------------------------------------------------------- */

void FixDtContact::reset_timestep()
{
  const double t_c = pair->contact_time();
  if (!std::isfinite(t_c)) return;    // no particles, or all contacts overdamped
  double dt = t_c / fraction;
  if (dtmax > 0.0 && dt > dtmax) dt = dtmax;
  if (dt == update->dt) return;

  update->update_time();
  update->dt = dt;
  update->dt_default = 0;
  force->pair->reset_dt();
  for (auto &ifix : modify->get_fix_list()) ifix->reset_dt();
  output->reset_dt();
}
