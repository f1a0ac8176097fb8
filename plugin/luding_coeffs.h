/* -*- c++ -*- ----------------------------------------------------------
   The coefficient blocks of Luding's contact law, read in one place for
   pair_coeff luding and fix wall/luding.  See docs/pair_luding.rst.
------------------------------------------------------------------------- */

#ifndef LMP_LUDING_COEFFS_H
#define LMP_LUDING_COEFFS_H

#include "luding_contact.h"

#include <array>
#include <string>
#include <utility>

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

  // every given coefficient, the cutoff last: the order of pair_style luding's restart files
  // (C: Coeffs or const Coeffs)
  constexpr int NCOEFF = 19;
  template <class C> std::array<decltype(&std::declval<C &>().k1), NCOEFF> coeff_values(C &c)
  {
    return {&c.k1,          &c.k2,          &c.kc,           &c.phi_f,        &c.gamma_n,
            &c.f0,          &c.slide.k,     &c.slide.gamma,  &c.slide.mu_s,   &c.slide.mu_d,
            &c.roll.k,      &c.roll.gamma,  &c.roll.mu_s,    &c.roll.mu_d,    &c.twist.k,
            &c.twist.gamma, &c.twist.mu_s,  &c.twist.mu_d,   &c.cutoff};
  }

  // The plastic limit delta*_max = plastic_depth * 2 a12 must lie within the smaller radius,
  // or the law is used where it means nothing.  2 a12 over the smaller radius is 1 for equal
  // spheres, up to 2 for unequal ones, and 2 against a wall: the largest plastic depth for
  // equal spheres and for walls.
  constexpr double PLASTIC_DEPTH_MAX_SPHERES = 1.0;
  constexpr double PLASTIC_DEPTH_MAX_WALL = 0.5;
  // an error naming phi_f and its meaningful range when c's plastic depth exceeds max_depth;
  // where says what the limit is for ("between equal spheres", "against a wall")
  void check_plastic_depth(LAMMPS *lmp, const std::string &command, const Coeffs &c, double max_depth,
                           const std::string &where);

  // a keyword's value as a number (integer), with an error naming the command and the keyword
  // when it is none (LAMMPS' own message names neither)
  double number(LAMMPS *lmp, const std::string &command, const std::string &keyword, const char *word);
  int integer(LAMMPS *lmp, const std::string &command, const std::string &keyword, const char *word);

}    // namespace Luding
}    // namespace LAMMPS_NS

#endif
