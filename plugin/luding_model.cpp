/* ----------------------------------------------------------------------
   The model a style of Luding's law holds (luding_model.h).
------------------------------------------------------------------------- */

#include "luding_model.h"

#include "luding_coeffs.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <limits>

using namespace LAMMPS_NS;
using namespace Luding;

namespace {
std::string modes_text(int modes)
{
  std::string text = "normal";
  for (const auto &[mode, block] : {std::pair<int, const char *>{SLIDE, "tangential"}, {ROLL, "rolling"},
                                    {TWIST, "twisting"}})
    if (modes & mode) text += std::string(" ") + block;
  return text;
}
}    // namespace

std::vector<double> Luding::smallest_masses(LAMMPS *lmp, int groupbit)
{
  Atom *atom = lmp->atom;
  constexpr double NONE = std::numeric_limits<double>::max();
  std::vector<double> local(atom->ntypes + 1, NONE), smallest(atom->ntypes + 1);
  for (int i = 0; i < atom->nlocal; i++)
    if (atom->mask[i] & groupbit) local[atom->type[i]] = std::min(local[atom->type[i]], atom->rmass[i]);
  MPI_Allreduce(local.data(), smallest.data(), atom->ntypes + 1, MPI_DOUBLE, MPI_MIN, lmp->world);
  for (double &m : smallest)
    if (m == NONE) m = 0.0;
  return smallest;
}

/* ---------------------------------------------------------------------- */

bool Luding::first_of(LAMMPS *lmp, const std::string &command, const std::string &key, const std::string &value,
                      const char *first, const char *second)
{
  if (value != first && value != second)
    lmp->error->all(FLERR, "Illegal {} command: {} {} (expected {} or {})", command, key, value, first, second);
  return value == first;
}

bool Luding::read_option(LAMMPS *lmp, const std::string &command, int narg, char **arg, int iarg,
                         GivenOptions &given)
{
  const std::string key = arg[iarg];
  if (key != "guard" && key != "spring_update" && key != "coulomb") return false;
  if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, command + " " + key, lmp->error);
  const std::string value = arg[iarg + 1];
  if (key == "guard") given.guard_stops = first_of(lmp, command, key, value, "error", "warn");
  else if (key == "coulomb") given.coulomb_net = !first_of(lmp, command, key, value, "repulsive", "net");
  else given.spring_first = !first_of(lmp, command, key, value, "after", "before");
  return true;
}

/* ---------------------------------------------------------------------- */

void Model::assign(int n)
{
  ntypes = n;
  const int nkinds = (shape == PAIRS) ? (n + 1) * (n + 1) : n + 1;
  coeffs.assign(nkinds, Coeffs());
  modes.assign(nkinds, -1);
}

std::string Model::name(int k) const
{
  if (shape == WALL) return fmt::format("type {} against the wall", k);
  return fmt::format("types {} {}", k / (ntypes + 1), k % (ntypes + 1));
}

int Model::read_blocks(LAMMPS *lmp, const std::string &command, int narg, char **arg, int iarg,
                       bool other_words_end, Coeffs &c, int &blocks) const
{
  const int next = read_coeffs(lmp, command, narg, arg, iarg, other_words_end, c, blocks);
  if (shape == PAIRS) check_plastic_depth(lmp, command, c, PLASTIC_DEPTH_MAX_SPHERES, "of equal spheres");
  else check_plastic_depth(lmp, command, c, PLASTIC_DEPTH_MAX_WALL, "against a wall");
  return next;
}

/* ----------------------------------------------------------------------
   a pair of two types with blocks that pair_coeff did not give takes their
   blocks mixed: geometric means, the cutoff (a sum of radii) as a diameter;
   unlike blocks cannot be mixed
------------------------------------------------------------------------- */

void Model::mix(LAMMPS *lmp, int **setflag)
{
  for (int i = 1; i <= ntypes; i++)
    for (int j = i + 1; j <= ntypes; j++) {
      // LAMMPS refuses the run when a type has no coefficients at all
      if (setflag[i][j] || !setflag[i][i] || !setflag[j][j]) continue;
      const int mi = modes[kind(i, i)], mj = modes[kind(j, j)];
      if (mi != mj)
        lmp->error->all(FLERR, "Pair luding: types {} and {} use different blocks ('{}' and '{}'): their "
                        "contact cannot be mixed; give it with 'pair_coeff {} {} normal ...' and the blocks it "
                        "needs", i, j, modes_text(mi), modes_text(mj), i, j);
      const auto a = coeff_values(coeffs[kind(i, i)]), b = coeff_values(coeffs[kind(j, j)]);
      Coeffs c;
      const auto mixed = coeff_values(c);
      for (int k = 0; k < NCOEFF - 1; k++) *mixed[k] = std::sqrt(*a[k] * *b[k]);
      c.cutoff = 0.5 * (*a[NCOEFF - 1] + *b[NCOEFF - 1]);
      set_derived(c);
      coeffs[kind(i, j)] = coeffs[kind(j, i)] = c;
      modes[kind(i, j)] = modes[kind(j, i)] = mi;
    }
}

void Model::summarize()
{
  layout_modes = -1;
  uniform_modes = MIXED;
  bool one_set = true;
  for (int m : modes) {
    if (m < 0) continue;
    if (layout_modes < 0) layout_modes = uniform_modes = m;
    one_set &= (m == uniform_modes);
    layout_modes |= m;
  }
  if (!one_set) uniform_modes = MIXED;
}

void Model::report_kernel(LAMMPS *lmp)
{
  std::string report;
  if (uniform_modes != MIXED) {
    report = fmt::format("one kernel for every {}: '{}'", shape == PAIRS ? "type pair" : "type", modes_text(uniform_modes));
  } else {
    std::vector<int> sets;
    for (int m : modes)
      if (m >= 0 && std::find(sets.begin(), sets.end(), m) == sets.end()) sets.push_back(m);
    std::sort(sets.begin(), sets.end());
    report = fmt::format("a mixture: {} with the kernel of their own mode set of", shape == PAIRS ? "contacts" : "atoms");
    for (std::size_t k = 0; k < sets.size(); k++) report += fmt::format("{} '{}'", k ? "," : "", modes_text(sets[k]));
  }
  if (report != last_kernel_report && lmp->comm->me == 0) utils::logmesg(lmp, "{}: {}\n", voice.name, report);
  last_kernel_report = report;
}

std::string Model::changed_layout() const
{
  if (stored_layout.size() != modes.size()) return {};
  for (std::size_t k = 0; k < modes.size(); k++)
    if (modes[k] >= 0 && stored_layout[k] != modes[k])
      return fmt::format("{}: '{}', before '{}'", name(k), modes_text(modes[k]),
                         stored_layout[k] < 0 ? "none" : modes_text(stored_layout[k]));
  return {};
}

/* ----------------------------------------------------------------------
   the guard (luding_guard.h): two spheres of the smallest masses of their
   types, or a sphere against a wall of infinite mass
------------------------------------------------------------------------- */

std::vector<Oscillator> Model::oscillators(LAMMPS *lmp, int groupbit) const
{
  std::vector<Oscillator> result;
  if (layout_modes < 0) return result;
  const std::vector<double> mmin = smallest_masses(lmp, groupbit);
  for (int i = 1; i <= ntypes; i++) {
    if (mmin[i] == 0.0) continue;
    if (shape == WALL && modes[i] >= 0) add_oscillators(coeffs[i], modes[i], wall_masses(1.0 / mmin[i]), name(i), result);
    for (int j = i; shape == PAIRS && j <= ntypes; j++)
      if (mmin[j] > 0.0 && modes[kind(i, j)] >= 0)
        add_oscillators(coeffs[kind(i, j)], modes[kind(i, j)], sphere_masses(1.0 / mmin[i] + 1.0 / mmin[j]),
                        name(kind(i, j)), result);
  }
  return result;
}

void Model::check_timestep(LAMMPS *lmp, int groupbit, double dt)
{
  Luding::check_timestep(lmp, voice, oscillators(lmp, groupbit), dt, options.spring_first, options.guard_stops,
                         last_guard_message);
}

void Model::start_run()
{
  deep_count = 0;
  deepest = 0.0;
  last_guard_message.clear();
}

void Model::report_overlaps(LAMMPS *lmp)
{
  bigint count = 0;
  double worst = 0.0;
  MPI_Allreduce(&deep_count, &count, 1, MPI_LMP_BIGINT, MPI_SUM, lmp->world);
  MPI_Allreduce(&deepest, &worst, 1, MPI_DOUBLE, MPI_MAX, lmp->world);
  deep_count = 0;    // the next run counts from zero
  deepest = 0.0;
  if (count > 0 && lmp->comm->me == 0)
    lmp->error->warning(FLERR, "{}: {} {} (worst overlap {:.3g} radii): the contact law is not meant for such "
                        "overlaps; {}", voice.name, count, voice.deep, worst, voice.deep_remedy);
}
