/* -*- c++ -*- ----------------------------------------------------------
   The coefficient blocks of Luding's contact law, read in one place for
   pair_coeff luding and fix wall/luding.  See docs/pair_luding.md.
------------------------------------------------------------------------- */

#ifndef LMP_LUDING_COEFFS_H
#define LMP_LUDING_COEFFS_H

#include "luding_contact.h"

#include <string>

namespace LAMMPS_NS {
class LAMMPS;
namespace Luding {

  // Read the blocks (normal, pulloff, tangential, rolling, twisting, cutoff) from
  // arg[iarg] on into c, check them, and set modes to the Mode bits of the friction
  // blocks given.  command names the caller in messages ("pair_coeff luding").
  // Reading stops at the end of arg or, when other_words_end is set, at the first
  // word that starts no block; otherwise such a word is an error.
  // Returns the index of the first word not read.
  int read_coeffs(LAMMPS *lmp, const std::string &command, int narg, char **arg, int iarg,
                  bool other_words_end, Coeffs &c, int &modes);

  // is word the name of a coefficient block?
  bool is_block(const std::string &word);

  // the coefficients derived from the given ones (the plastic depth)
  void set_derived(Coeffs &c);

}    // namespace Luding
}    // namespace LAMMPS_NS

#endif
