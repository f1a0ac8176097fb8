/* -*- c++ -*- ----------------------------------------------------------
   fix dt/contact: a time step that follows the contact duration of pair
   style luding as particles grow or shrink.  See docs/fix_dt_contact.rst.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_DT_CONTACT_H
#define LMP_FIX_DT_CONTACT_H

#include "fix.h"
#include "luding_clients.h"

namespace LAMMPS_NS {

class FixDtContact : public Fix {
 public:
  FixDtContact(class LAMMPS *, int, char **);

  int setmask() override;
  void init() override;
  void end_of_step() override;
  double compute_scalar() override;

 private:
  double fraction;    // dt = t_c / fraction
  double dtmax;       // upper bound of dt (0: none)
  Luding::ContactClock *pair;    // the pair style whose contact duration the step follows

  void reset_timestep();
};

}    // namespace LAMMPS_NS

#endif
