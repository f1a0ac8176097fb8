/* -*- c++ -*- ----------------------------------------------------------
   What fixes that change sizes, masses or the time step ask of the styles
   of Luding's law, as small interfaces those styles implement: fix grow and
   fix dt/contact reach pair_style luding and fix wall/luding through them,
   not through the concrete classes.
------------------------------------------------------------------------- */

#ifndef LMP_LUDING_CLIENTS_H
#define LMP_LUDING_CLIENTS_H

namespace LAMMPS_NS {
namespace Luding {

  // a style whose time-step guard depends on the particles' masses (pair_style luding,
  // fix wall/luding): a fix that changes masses asks it to check again (collective)
  class TimestepGuarded {
   public:
    virtual void check_timestep() = 0;

   protected:
    ~TimestepGuarded() = default;    // not deleted through the interface (LAMMPS owns the style)
  };

  // a style that knows the shortest duration of its contacts for the masses present
  // (pair_style luding): fix dt/contact follows it
  class ContactClock {
   public:
    virtual double contact_time() = 0;

   protected:
    ~ContactClock() = default;
  };

}    // namespace Luding
}    // namespace LAMMPS_NS

#endif
