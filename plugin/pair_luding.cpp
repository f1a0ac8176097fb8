/* ----------------------------------------------------------------------
   pair_style luding: Luding's elasto-plastic adhesive contact law with
   sliding, rolling and torsion resistance.  See docs/pair_luding.rst.
------------------------------------------------------------------------- */

#include "pair_luding.h"

#include "luding_coeffs.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "math_const.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <array>
#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace Luding;

static const char cite_pair_luding[] =
    "pair_style luding: S. Luding, Granular Matter 10, 235 (2008)\n\n"
    "@Article{Luding08,\n"
    " author = {S. Luding},\n"
    " title = {Cohesive, frictional powders: contact models for tension},\n"
    " journal = {Granular Matter},\n"
    " year = 2008,\n"
    " volume = 10,\n"
    " pages = {235--246}\n"
    "}\n\n";

/* ---------------------------------------------------------------------- */

PairLuding::PairLuding(LAMMPS *lmp) :
    Pair(lmp),
    model(Model::PAIRS,
          {"Pair luding", "'pair_style luding spring_update before'", "'pair_style luding guard warn'",
           "contact evaluations had an overlap larger than the smaller radius",
           "lower the growth rate or the time step"}),
    maxrad(nullptr), fix_history(nullptr), initialized_since_setup(false), had_setup(false)
{
  if (lmp->citeme) lmp->citeme->add(cite_pair_luding);
  single_enable = 1;
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
  size_history = 1;
  nondefault_history_transfer = 1;
  single_extra = 12;
  svector = new double[single_extra];
  // compute pair luding: [1] contact evaluations deeper than the smaller radius on this rank
  // since the style was made (compute pair sums the ranks)
  nextra = 1;
  pvector = new double[nextra];
  pvector[0] = 0.0;

  // placeholder so that the history fix keeps its place in the fix list
  // a fixed ID, so that read_restart finds the history whatever pair styles came
  // before; a second live instance (pair hybrid) gets a numbered one
  history_id = "NEIGH_HISTORY_LUDING";
  if (modify->get_fix_by_id(history_id) || modify->get_fix_by_id(history_id + "_DUMMY"))
    history_id += std::to_string(instance_me);
  modify->add_fix(history_id + "_DUMMY all DUMMY");
}

PairLuding::~PairLuding()
{
  if (copymode) return;
  delete[] svector;
  delete[] pvector;
  if (modify->get_fix_by_id(history_id)) modify->delete_fix(history_id);
  if (modify->get_fix_by_id(history_id + "_DUMMY")) modify->delete_fix(history_id + "_DUMMY");
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    delete[] maxrad;
  }
}

/* ---------------------------------------------------------------------- */

void PairLuding::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) setflag[i][j] = 0;
  model.assign(atom->ntypes);
  maxrad = new double[n];
}

/* ---------------------------------------------------------------------- */

void PairLuding::settings(int narg, char **arg)
{
  GivenOptions given;
  for (int iarg = 0; iarg < narg; iarg += 2)
    if (!read_option(lmp, "pair_style luding", narg, arg, iarg, given))
      error->all(FLERR, "Illegal pair_style luding command: unexpected argument {}", arg[iarg]);
  model.options = given.over(Options());
}

void PairLuding::coeff(int narg, char **arg)
{
  if (narg < 3) utils::missing_cmd_args(FLERR, "pair_coeff luding", error);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  Coeffs c;
  int blocks = 0;
  model.read_blocks(lmp, "pair_coeff luding", narg, arg, 2, false, c, blocks);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      model.coeffs[model.kind(i, j)] = model.coeffs[model.kind(j, i)] = c;
      model.modes[model.kind(i, j)] = model.modes[model.kind(j, i)] = blocks;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients: no type pair in {} {}", arg[0], arg[1]);
}

/* ---------------------------------------------------------------------- */

void PairLuding::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Pair luding requires atom attributes radius, rmass, omega and torque "
               "(atom_style sphere)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "Pair luding requires ghost atoms to store velocities: use comm_modify vel yes");
  // with newton on the history fix sums contact records back to their owners, which CommTiled
  // cannot do (LAMMPS would stop at the run's set-up with "Reverse comm fix variable ...")
  if (comm->style == Comm::TILED && force->newton_pair)
    error->all(FLERR, "Pair luding with comm_style tiled requires newton off: LAMMPS' neighbor-history "
               "fix cannot send contact histories back to their owners on a tiled domain");

  set_pair_modes();
  model.report_kernel(lmp);
  size_history = history_size(model.layout_modes);

  neighbor->add_request(this, NeighConst::REQ_SIZE | NeighConst::REQ_HISTORY);

  // the stored springs are laid out by the modes of their pairs: with other modes they mean nothing
  const std::string changed = model.changed_layout();
  // no suffix: with -sf omp LAMMPS would make it NEIGH_HISTORY/OMP, which ignores transfer_history()
  // and hands every slot over negated, delta_max and the rolling and torsion springs too
  // (docs/upstream.md); the history is kept between steps, not in the threaded force loop
  const std::string args = " all " + history_fix_style() + " " + std::to_string(size_history);
  if (fix_history == nullptr) {
    if (!changed.empty())
      error->all(FLERR, "Pair luding: the blocks differ from the restart file's ({}): its contact "
                 "histories would be misread; give the file's blocks, or start from a data file", changed);
    fix_history = dynamic_cast<FixNeighHistory *>(
        modify->replace_fix(history_id + "_DUMMY", history_id + args, 0));
  } else {
    fix_history = dynamic_cast<FixNeighHistory *>(modify->get_fix_by_id(history_id));
    if (!fix_history) error->all(FLERR, "Pair luding: could not find its history fix {}", history_id);
    if (!changed.empty()) {
      if (comm->me == 0)
        error->warning(FLERR, "Pair luding: the blocks changed between runs ({}): all contacts start "
                       "again without history", changed);
      modify->delete_fix(history_id);
      fix_history = dynamic_cast<FixNeighHistory *>(modify->add_fix(history_id + args, 0));
    }
  }
  fix_history->pair = this;
  model.keep_layout();

  set_max_radii();
  initialized_since_setup = true;
}

/* ----------------------------------------------------------------------
   the blocks of every type pair: given by pair_coeff, or mixed from two types
   with the same blocks (unlike blocks need their own pair_coeff I J); the
   history layout is the union of them all
------------------------------------------------------------------------- */

void PairLuding::set_pair_modes()
{
  model.mix(lmp, setflag);
  model.summarize();
  if (model.layout_modes < 0) error->all(FLERR, "All pair coeffs are not set");
}

/* ----------------------------------------------------------------------
   largest radius each type has or will reach: the pair cutoff (and so the
   ghost cutoff) must cover particles that grow during the run
------------------------------------------------------------------------- */

void PairLuding::set_max_radii()
{
  const int n = atom->ntypes + 1;
  std::vector<double> local(n, 0.0);
  for (int itype = 1; itype < n; itype++)
    for (const auto &fix : modify->get_fix_list()) {
      int dim = itype;
      auto *r = static_cast<double *>(fix->extract("radius", dim));
      if (r && *r > local[itype]) local[itype] = *r;
    }
  const double *radius = atom->radius;
  const int *type = atom->type;
  std::vector<double> smallest(n, std::numeric_limits<double>::infinity());
  for (int i = 0; i < atom->nlocal; i++) {
    local[type[i]] = MAX(local[type[i]], radius[i]);
    smallest[type[i]] = MIN(smallest[type[i]], radius[i]);
  }
  MPI_Allreduce(local.data(), maxrad, n, MPI_DOUBLE, MPI_MAX, world);
  minrad.assign(n, 0.0);
  MPI_Allreduce(smallest.data(), minrad.data(), n, MPI_DOUBLE, MPI_MIN, world);
}

/* ----------------------------------------------------------------------
   pair_coeff refuses a plastic limit beyond the radius of equal spheres; between
   unequal ones it lies deeper (2 a12 / a_small = 2 a_big / (a_small + a_big)):
   warn once when the sizes present put it beyond the smaller radius
------------------------------------------------------------------------- */

void PairLuding::warn_deep_plastic_limit(int i, int j)
{
  const int n = atom->ntypes + 1;
  if (plastic_warned.size() != static_cast<std::size_t>(n * n)) plastic_warned.assign(n * n, 0);
  const double depth = coeff_of(i, j).plastic_depth;
  if (plastic_warned[i * n + j] || std::isinf(depth) || depth <= PLASTIC_DEPTH_MAX_SPHERES / 2.0) return;
  // the smallest sphere of one type against the largest of the other
  double worst = 0.0, small = 0.0, big = 0.0;
  for (const auto &[s, b] : {std::pair<double, double>{minrad[i], maxrad[j]}, {minrad[j], maxrad[i]}}) {
    if (!std::isfinite(s) || b <= 0.0) continue;
    const double reach = depth * 2.0 * b / (s + b);    // delta*_max over the smaller radius
    if (reach > worst) worst = reach, small = s, big = b;
  }
  if (worst <= 1.0) return;
  plastic_warned[i * n + j] = 1;
  if (comm->me == 0)
    error->warning(FLERR, "Pair luding: the plastic limit of types {} {} (phi_f {}) lies {:.3g} times "
                   "the smaller radius deep between spheres of radii {:.4g} and {:.4g}: the law is "
                   "not meant for such overlaps; use phi_f <= {:.4g} for this size ratio", i, j,
                   coeff_of(i, j).phi_f, worst, small, big, coeff_of(i, j).phi_f / worst);
}

/* ---------------------------------------------------------------------- */

double PairLuding::init_one(int i, int j)
{
  warn_deep_plastic_limit(i, j);
  double cut = MAX(maxrad[i] + maxrad[j], coeff_of(i, j).cutoff);
  if (cut == 0.0) {
    // no particle of these types (yet): any positive cutoff keeps the bins sane
    for (int k = 1; k <= atom->ntypes; k++) cut = MAX(cut, 2.0 * maxrad[k]);
  }
  return cut;
}

/* ---------------------------------------------------------------------- */

void PairLuding::setup()
{
  initialized_since_setup = false;
  had_setup = true;
  model.start_run();
  check_timestep();
}

void PairLuding::reset_dt()
{
  check_timestep();
}

/* ----------------------------------------------------------------------
   Time-step guard (luding_guard.h): each mode of each type pair present, on
   the smallest masses of the two types.
------------------------------------------------------------------------- */

double PairLuding::contact_time()
{
  return Luding::contact_time(model.oscillators(lmp, 1));    // group all
}

void PairLuding::check_timestep()
{
  model.check_timestep(lmp, 1, update->dt);
}

void PairLuding::finish()
{
  model.report_overlaps(lmp);
}

void *PairLuding::extract(const char *name, int &dim)
{
  dim = 0;
  return (strcmp(name, "luding/model") == 0) ? &model : nullptr;
}

/* ---------------------------------------------------------------------- */

// serial tallies straight into the pair's accumulators
struct PairLuding::SerialSink {
  PairLuding *pair;
  bigint overlaps = 0;
  double worst = 0.0;
  void tally(int i, int j, int nlocal, int newton_pair, double energy, const double *fc,
             const double *del)
  {
    pair->ev_tally_xyz(i, j, nlocal, newton_pair, energy, 0.0, fc[0], fc[1], fc[2], del[0], del[1],
                       del[2]);
  }
  void add_virial(const double *v)
  {
    for (int k = 0; k < 6; k++) pair->virial[k] += v[k];
  }
  void overlap(double ratio)
  {
    overlaps++;
    worst = MAX(worst, ratio);
  }
};

void PairLuding::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  SerialSink sink{this};
  eval_range(0, list->inum, atom->f, atom->torque, sink);
  report_overlap(sink.overlaps, sink.worst);
}

void PairLuding::report_overlap(bigint count, double worst)
{
  pvector[0] += static_cast<double>(count);
  model.add_overlaps(count, worst);
}

/* ----------------------------------------------------------------------
   single(): the contact as it stands, without advancing its history.
   svector: delta, delta_max, f_n, |f_t|, |f_r|, |f_o|, 1/0 for sliding,
   rolling and twisting slipping, and the contact force on i (x, y, z: normal
   and sliding, for the contact stress; fforce is the normal part only).
------------------------------------------------------------------------- */

double PairLuding::single(int i, int j, int itype, int jtype, double rsq, double /*factor_coul*/,
                          double /*factor_lj*/, double &fforce)
{
  const double *radius = atom->radius;
  const double radsum = radius[i] + radius[j];
  for (int m = 0; m < single_extra; m++) svector[m] = 0.0;
  fforce = 0.0;
  if (rsq >= radsum * radsum || model.layout_modes < 0) return 0.0;

  // this contact's history: under i, or (the caller's list may hold the pair the other way
  // round) under j, seen from i
  constexpr int NH_MAX = history_size(SLIDE | ROLL | TWIST);
  double history[NH_MAX] = {0.0}, swapped[NH_MAX];
  if (!stored_history(i, j, history) && stored_history(j, i, swapped))
    transfer_history(swapped, history, jtype, itype);

  double **x = atom->x;
  const double del[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
  const Touch touch = sphere_touch(del, rsq, radius[i], radius[j]);
  const Motion motion{atom->v[i], atom->v[j], atom->omega[i], atom->omega[j]};
  double fc[3], ti[3], tj[3];
  Report r;
  const Coeffs &c = coeff_of(itype, jtype);
  const Scheme scheme{update->dt, model.options.spring_first, model.options.coulomb_net};
  with_modes(model.modes[model.kind(itype, jtype)],
             [&](auto m) { contact<decltype(m)::value, REPORT>(c, touch, motion, history, scheme, fc, ti, tj, r); });
  fforce = r.fn / std::sqrt(rsq);
  const double values[] = {r.delta, r.delta_max, r.fn, r.ft, r.fr, r.fo,
                           double((r.sliding & SLIDE) != 0), double((r.sliding & ROLL) != 0),
                           double((r.sliding & TWIST) != 0), fc[0], fc[1], fc[2]};
  memcpy(svector, values, sizeof(values));
  return r.energy;
}

/* ----------------------------------------------------------------------
   the history a holds for contact (a,b) in the pair's neighbor list, into
   record; false where b is not in a's list.  A ghost a (a periodic image, or
   an atom of another rank) has no list: its owner's list holds the contact if
   this rank owns it, with b's image at the same separation
------------------------------------------------------------------------- */

bool PairLuding::stored_history(int a, int b, double *record)
{
  const int owner = list_owner(a);
  if (owner < 0) return false;
  const int *jlist = list->firstneigh[owner];
  for (int jj = 0; jj < list->numneigh[owner]; jj++)
    if (same_partner(owner, jlist[jj] & NEIGHMASK, a, b)) {
      memcpy(record, &fix_history->firstvalue[owner][size_history * jj], size_history * sizeof(double));
      return true;
    }
  return false;
}

int PairLuding::list_owner(int a) const
{
  if (a < atom->nlocal) return a;
  const int owner = (atom->map_style != Atom::MAP_NONE) ? atom->map(atom->tag[a]) : -1;
  return (owner >= 0 && owner < atom->nlocal) ? owner : -1;
}

bool PairLuding::same_partner(int owner, int k, int a, int b) const
{
  if (atom->tag[k] != atom->tag[b]) return false;
  double **x = atom->x;
  double mismatch = 0.0, size = 0.0;
  for (int d = 0; d < 3; d++) {
    mismatch += std::fabs((x[owner][d] - x[k][d]) - (x[a][d] - x[b][d]));
    size += std::fabs(x[a][d] - x[b][d]);
  }
  return mismatch <= 1e-9 * size;
}

/* ----------------------------------------------------------------------
   history of contact (i,j) as seen from (j,i): n flips, so delta_max and the
   rolling spring (odd in both n and omega_i - omega_j) and the torsion scalar
   keep their values; the sliding spring flips with the relative velocity
------------------------------------------------------------------------- */

void PairLuding::transfer_history(double *source, double *target, int itype, int jtype)
{
  for (int k = 0; k < size_history; k++) target[k] = source[k];
  const int modes = model.modes[model.kind(itype, jtype)];
  if (modes & SLIDE)
    for (int d = 0; d < 3; d++) target[slide_slot(modes) + d] = -source[slide_slot(modes) + d];
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Restart layout, version RESTART_FORMAT: the format word, one int of settings
   (bit 0 guard error, bit 1 spring_update before, bit 2 coulomb net), the
   number of coefficients per type pair, then per type pair i <= j its setflag
   and, where set, the coefficients in the order of coeff_values() and its mode
   bits.  A new coefficient raises RESTART_FORMAT; files of another layout are
   refused instead of misread.
------------------------------------------------------------------------- */

constexpr int RESTART_FORMAT = 20261215;

void PairLuding::write_restart(FILE *fp)
{
  // write_restart without noinit initializes and migrates the atoms first: LAMMPS' neighbor-history
  // fix then stores scrambled contact histories, on any number of ranks (docs/upstream.md)
  if (had_setup && initialized_since_setup && comm->me == 0)
    error->warning(FLERR, "Pair luding: write_restart without 'noinit' after a run: LAMMPS re-initializes "
                   "and migrates the atoms first, which scrambles the contact histories it writes (and "
                   "those the run continues with); write the file with 'write_restart FILE noinit' after a run");
  const int head[3] = {RESTART_FORMAT,
                       (model.options.guard_stops ? 1 : 0) | (model.options.spring_first ? 2 : 0) |
                           (model.options.coulomb_net ? 4 : 0), NCOEFF};
  fwrite(head, sizeof(int), 3, fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (!setflag[i][j]) continue;
      double values[NCOEFF];
      const auto fields = coeff_values(model.coeffs[model.kind(i, j)]);
      for (int k = 0; k < NCOEFF; k++) values[k] = *fields[k];
      fwrite(values, sizeof(double), NCOEFF, fp);
      fwrite(&model.modes[model.kind(i, j)], sizeof(int), 1, fp);
    }
}

void PairLuding::read_restart(FILE *fp)
{
  allocate();
  const int me = comm->me;
  const int n = atom->ntypes + 1;
  int head[3] = {0, 0, 0};
  if (me == 0) utils::sfread(FLERR, head, sizeof(int), 3, fp, nullptr, error);
  MPI_Bcast(head, 3, MPI_INT, 0, world);
  if (head[0] != RESTART_FORMAT || head[2] != NCOEFF)
    error->all(FLERR, "Pair luding: the restart file holds its coefficients in another layout (format "
               "word {}, {} coefficients; this plugin writes {} with {}): write it again with this "
               "plugin, or read it with the plugin that wrote it", head[0], head[2], RESTART_FORMAT, NCOEFF);
  model.options = {(head[1] & 1) != 0, (head[1] & 2) != 0, (head[1] & 4) != 0};
  for (int i = 1; i < n; i++)
    for (int j = i; j < n; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (!setflag[i][j]) continue;
      double values[NCOEFF];
      if (me == 0) {
        utils::sfread(FLERR, values, sizeof(double), NCOEFF, fp, nullptr, error);
        utils::sfread(FLERR, &model.modes[model.kind(i, j)], sizeof(int), 1, fp, nullptr, error);
      }
      MPI_Bcast(values, NCOEFF, MPI_DOUBLE, 0, world);
      MPI_Bcast(&model.modes[model.kind(i, j)], 1, MPI_INT, 0, world);
      Coeffs &c = model.coeffs[model.kind(i, j)];
      const auto fields = coeff_values(c);
      for (int k = 0; k < NCOEFF; k++) *fields[k] = values[k];
      set_derived(c);
      model.coeffs[model.kind(j, i)] = c;
      model.modes[model.kind(j, i)] = model.modes[model.kind(i, j)];
    }
  // the contact histories in the file are laid out by these modes
  set_pair_modes();
  model.keep_layout();
}

/* ---------------------------------------------------------------------- */

double PairLuding::memory_usage()
{
  return Pair::memory_usage() + model.coeffs.size() * sizeof(Coeffs) + model.modes.size() * sizeof(int);
}
