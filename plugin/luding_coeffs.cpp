/* ----------------------------------------------------------------------
   The coefficient blocks of Luding's contact law (pair_coeff luding,
   fix wall/luding).  See docs/pair_luding.rst.
------------------------------------------------------------------------- */

#include "luding_coeffs.h"

#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <cmath>
#include <limits>

using namespace LAMMPS_NS;
using namespace Luding;

namespace {
// read the numbers of one block (keyword at arg[iarg]) into values;
// returns the index after the block
int read_block(LAMMPS *lmp, const std::string &command, const std::string &names, int iarg, int narg,
               char **arg, double *values, int nvalues)
{
  const std::string block = arg[iarg];
  int given = 0;
  while (iarg + 1 + given < narg && utils::is_double(arg[iarg + 1 + given])) given++;
  if (given < nvalues) {
    const std::string next = (iarg + 1 + given < narg) ? arg[iarg + 1 + given] : "end of line";
    lmp->error->all(FLERR, "{}: block '{}' needs {} numbers ({}), got {} before '{}'", command, block,
                    nvalues, names, given, next);
  }
  for (int k = 0; k < nvalues; k++) values[k] = utils::numeric(FLERR, arg[iarg + 1 + k], false, lmp);
  return iarg + 1 + nvalues;
}

void check_friction(Error *error, const std::string &command, const char *block, const Friction &c)
{
  if (c.k <= 0.0) error->all(FLERR, "{}: {} stiffness must be > 0, got {}", command, block, c.k);
  if (c.gamma < 0.0) error->all(FLERR, "{}: {} viscosity must be >= 0, got {}", command, block, c.gamma);
  if (c.mu_s < 0.0 || c.mu_d < 0.0)
    error->all(FLERR, "{}: {} coefficients must be >= 0, got static {} dynamic {}", command, block,
               c.mu_s, c.mu_d);
  if (c.mu_d > c.mu_s)
    error->all(FLERR, "{}: {} dynamic coefficient {} exceeds the static one {}", command, block,
               c.mu_d, c.mu_s);
}

void check_normal(Error *error, const std::string &command, const Coeffs &c)
{
  if (c.k1 <= 0.0) error->all(FLERR, "{}: normal k1 must be > 0, got {}", command, c.k1);
  if (c.k2 <= 0.0) error->all(FLERR, "{}: normal k2 must be > 0, got {}", command, c.k2);
  if (c.k1 > c.k2)
    error->all(FLERR, "{}: normal k1 = {} exceeds k2 = {} (loading is softer than unloading)",
               command, c.k1, c.k2);
  if (c.kc < 0.0) error->all(FLERR, "{}: normal kc must be >= 0, got {}", command, c.kc);
  if (c.phi_f <= 0.0) error->all(FLERR, "{}: normal phi_f must be > 0, got {}", command, c.phi_f);
  if (c.gamma_n < 0.0) error->all(FLERR, "{}: normal gamma_n must be >= 0, got {}", command, c.gamma_n);
}
}    // namespace

bool Luding::is_block(const std::string &word)
{
  return word == "normal" || word == "pulloff" || word == "cutoff" || word == "tangential" ||
      word == "rolling" || word == "twisting";
}

int Luding::read_coeffs(LAMMPS *lmp, const std::string &command, int narg, char **arg, int iarg,
                        bool other_words_end, Coeffs &c, int &modes)
{
  Error *error = lmp->error;
  c = Coeffs();
  modes = 0;
  bool has_normal = false;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    double v[5];
    if (key == "normal") {
      iarg = read_block(lmp, command, "k1 k2 kc phi_f gamma_n", iarg, narg, arg, v, 5);
      c.k1 = v[0], c.k2 = v[1], c.kc = v[2], c.phi_f = v[3], c.gamma_n = v[4];
      has_normal = true;
    } else if (key == "pulloff") {
      iarg = read_block(lmp, command, "f0", iarg, narg, arg, v, 1);
      c.f0 = v[0];
      if (c.f0 < 0.0) error->all(FLERR, "{}: pulloff f0 must be >= 0, got {}", command, c.f0);
    } else if (key == "cutoff") {
      iarg = read_block(lmp, command, "distance", iarg, narg, arg, v, 1);
      c.cutoff = v[0];
      if (c.cutoff <= 0.0) error->all(FLERR, "{}: cutoff must be > 0, got {}", command, c.cutoff);
    } else if (key == "tangential" || key == "rolling" || key == "twisting") {
      const int mode = (key == "tangential") ? SLIDE : (key == "rolling") ? ROLL : TWIST;
      iarg = read_block(lmp, command, "k gamma mu_s mu_d", iarg, narg, arg, v, 4);
      Friction &f = (mode == SLIDE) ? c.slide : (mode == ROLL) ? c.roll : c.twist;
      f = Friction{v[0], v[1], v[2], v[3]};
      // with zero coefficients the mode can carry no force: leave it out
      if (f.mu_s == 0.0 && f.mu_d == 0.0) {
        f = Friction();
        modes &= ~mode;
      } else {
        check_friction(error, command, key.c_str(), f);
        modes |= mode;
      }
    } else if (other_words_end) {
      break;
    } else {
      error->all(FLERR, "{}: unknown block '{}' (expected normal, pulloff, tangential, rolling, "
                 "twisting or cutoff)", command, key);
    }
  }
  if (!has_normal) error->all(FLERR, "{}: the 'normal' block is required", command);
  check_normal(error, command, c);
  set_derived(c);
  return iarg;
}

void Luding::set_derived(Coeffs &c)
{
  // delta*_max = k2 / (k2 - k1) phi_f 2 a12; without plasticity it is never reached
  c.plastic_depth = (c.k2 > c.k1) ? c.k2 / (c.k2 - c.k1) * c.phi_f
                                  : std::numeric_limits<double>::infinity();
}

void Luding::check_plastic_depth(LAMMPS *lmp, const std::string &command, const Coeffs &c,
                                 double max_depth, const std::string &where)
{
  // without plasticity (k1 = k2) the limit is never reached: infinite depth
  if (std::isinf(c.plastic_depth) || c.plastic_depth <= max_depth) return;
  lmp->error->all(FLERR, "{}: normal phi_f {} with k1 {} and k2 {} puts the plastic limit "
                  "delta*_max = {:.4g} x 2 a12 beyond the particle radius {}; meaningful values "
                  "are phi_f <= (1 - k1/k2) x {} = {:.4g} (typically 0.01 to 0.2)", command, c.phi_f,
                  c.k1, c.k2, c.plastic_depth, where, max_depth, (1.0 - c.k1 / c.k2) * max_depth);
}

double Luding::number(LAMMPS *lmp, const std::string &command, const std::string &keyword, const char *word)
{
  if (!utils::is_double(word))
    lmp->error->all(FLERR, "{}: {} expects a number, got '{}'", command, keyword, word);
  return utils::numeric(FLERR, word, false, lmp);
}

int Luding::integer(LAMMPS *lmp, const std::string &command, const std::string &keyword, const char *word)
{
  if (!utils::is_integer(word))
    lmp->error->all(FLERR, "{}: {} expects an integer, got '{}'", command, keyword, word);
  return utils::inumeric(FLERR, word, false, lmp);
}
