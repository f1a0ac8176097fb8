/* -*- c++ -*- ----------------------------------------------------------
   The model a style of Luding's law holds: per kind of contact (each type
   pair, or each type against a wall) its coefficient blocks and mode set,
   the history layout and kernel they make, the scheme's options, the time-
   step guard and the report of deep overlaps.  pair_style luding (/omp, /kk)
   and fix wall/luding (/kk) each hold one; fix wall/luding ... pair reads the
   pair style's through Pair::extract("luding/model").  See docs/pair_luding.rst.
------------------------------------------------------------------------- */

#ifndef LMP_LUDING_MODEL_H
#define LMP_LUDING_MODEL_H

#include "luding_contact.h"
#include "luding_guard.h"

#include "lmptype.h"

#include <algorithm>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
namespace Luding {

  // the scheme's options: guard, spring_update and coulomb of pair_style luding and fix wall/luding
  struct Options {
    bool guard_stops = true;      // guard error: an unstable time step stops the run
    bool spring_first = false;    // spring_update before
    bool coulomb_net = false;     // coulomb net
  };

  // the options a command gave (-1: not given)
  struct GivenOptions {
    int guard_stops = -1, spring_first = -1, coulomb_net = -1;
    Options over(const Options &fallback) const
    {
      auto pick = [](int given, bool other) { return given < 0 ? other : given == 1; };
      return {pick(guard_stops, fallback.guard_stops), pick(spring_first, fallback.spring_first),
              pick(coulomb_net, fallback.coulomb_net)};
    }
  };

  // true for value == first, false for value == second; otherwise an error naming the keyword
  bool first_of(LAMMPS *lmp, const std::string &command, const std::string &key, const std::string &value,
                const char *first, const char *second);
  // the option at arg[iarg] (guard, spring_update or coulomb, and its value) into given;
  // false when arg[iarg] names no option
  bool read_option(LAMMPS *lmp, const std::string &command, int narg, char **arg, int iarg, GivenOptions &given);

  // the smallest mass of each type among the atoms of a group on all ranks (0: none) (collective)
  std::vector<double> smallest_masses(LAMMPS *lmp, int groupbit);

  class Model {
   public:
    enum Shape { PAIRS, WALL };    // kinds: type pairs i j, or types against a wall
    Model(Shape shape, GuardStyle voice) : shape(shape), voice(std::move(voice)) {}

    std::vector<Coeffs> coeffs;    // per kind
    std::vector<int> modes;        // per kind: Mode bits of its blocks, -1 where none are given
    Options options;
    int layout_modes = -1;          // union of the kinds' modes: the history record's layout (-1: none yet)
    int uniform_modes = MIXED;      // the one mode set of every kind, or MIXED

    // every kind without blocks, for ntypes atom types
    void assign(int ntypes);
    int kind(int i, int j) const { return i * (ntypes + 1) + j; }    // PAIRS
    std::string name(int kind) const;                               // "types 1 2", "type 1 against the wall"

    // read blocks from arg[iarg] on (luding_coeffs.h) and check their plastic limit for this shape
    int read_blocks(LAMMPS *lmp, const std::string &command, int narg, char **arg, int iarg,
                    bool other_words_end, Coeffs &c, int &blocks) const;
    // PAIRS: the pairs of two types with blocks that were not given, mixed (an error for unlike blocks)
    void mix(LAMMPS *lmp, int **setflag);
    // layout_modes and uniform_modes from the kinds with blocks
    void summarize();

    // say (rank 0, into the log, when it changed) which kernel dispatch() runs: the one mode set's
    // for the whole loop, or a mixture's sets
    void report_kernel(LAMMPS *lmp);

    // body(std::integral_constant<int, MODES>) with the kinds' one mode set, or MIXED
    template <class Body> void dispatch(Body &&body) const
    {
      if (uniform_modes == MIXED) body(std::integral_constant<int, MIXED>());
      else with_modes(uniform_modes, body);
    }

    // the stored contact histories were laid out by other modes: the first kind that differs,
    // described ("types 1 1: 'normal tangential', before 'normal'"), or empty
    std::string changed_layout() const;
    std::vector<int> stored_layout;    // the modes the stored histories were made with (empty: none)
    void keep_layout() { stored_layout = modes; }

    // the guard: every mode of every kind present (in the group) as a damped oscillator on the
    // smallest masses present (collective)
    std::vector<Oscillator> oscillators(LAMMPS *lmp, int groupbit) const;
    void check_timestep(LAMMPS *lmp, int groupbit, double dt);

    // a run starts: the guard speaks again, the deep overlaps are counted from zero
    void start_run();
    void add_overlaps(bigint count, double worst)
    {
      deep_count += count;
      deepest = std::max(deepest, worst);
    }
    // the run's deep overlaps over all ranks, warned about (collective)
    void report_overlaps(LAMMPS *lmp);

   private:
    Shape shape;
    GuardStyle voice;
    int ntypes = 0;
    bigint deep_count = 0;    // contact evaluations deeper than a radius this run, and the
    double deepest = 0.0;     // deepest of them over its radius
    std::string last_guard_message;
    std::string last_kernel_report;
  };

}    // namespace Luding
}    // namespace LAMMPS_NS

#endif
