/* ----------------------------------------------------------------------
   fix grow: every N steps each particle's radius is multiplied by
   exp(RATE dt N) (da/dt = g_r a) and its mass follows at its own, fixed
   material density; growth stops exactly at a target volume fraction of
   the periodic box or of a container region.  See docs/fix_grow.rst.
------------------------------------------------------------------------- */

#include "fix_grow.h"

#include "luding_clients.h"
#include "luding_coeffs.h"

#include "atom.h"
#include "atom_vec.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "math_const.h"
#include "memory.h"
#include "neighbor.h"
#include "modify.h"
#include "pair.h"
#include "region.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;
using MathConst::MY_4PI3;

namespace {
// a radius this much (relative) above the cutoff's allowance is rounding, not overgrowth
constexpr double CUTOFF_SLACK = 1e-10;
// the pair re-checks its time step when the smallest mass moved by this fraction
constexpr double MASS_CHECK_FRACTION = 0.05;
// a volume fraction this close to the target counts as reached when a run starts
constexpr double TARGET_SLACK = 1e-12;
// a container region's volume is counted on this many cell centres per axis of its bounding box
constexpr int REGION_CELLS = 256;

bool has_field(const std::vector<std::string> &fields, const char *name)
{
  return std::find(fields.begin(), fields.end(), name) != fields.end();
}
}    // namespace

/* ---------------------------------------------------------------------- */

static const char cite_fix_grow[] =
    "fix grow: S. Luding, isotropic compression by particle growth\n\n"
    "@Misc{LudingIsotropic,\n"
    " author = {S. Luding},\n"
    " title = {Isotropic compression of cohesive-frictional particles with rolling resistance}\n"
    "}\n\n";

FixGrow::FixGrow(LAMMPS *lmp, int narg, char **arg) :
    FixAtomRows(lmp, narg, arg), rate(0.0), target(0.0), growing(1), xbuild(nullptr), nmax_build(0), have_build(false), dlog(0.0), nevents(0), lnscale(0.0),
    volref(0.0), sumref(0.0), amaxref(0.0), aother(0.0), mminref(0.0), count(0),
    region_volume(0.0), amax_build(0.0), mmin_check(0.0), extract_radius(0.0)
{
  if (lmp->citeme) lmp->citeme->add(cite_fix_grow);
  if (narg < 4) utils::missing_cmd_args(FLERR, "fix grow", error);

  rate = Luding::number(lmp, "Fix grow", "RATE", arg[3]);
  if (rate == 0.0)
    error->all(FLERR, "Fix grow: RATE must be nonzero (positive grows, negative shrinks), got {}",
               arg[3]);

  nevery = 1;
  bool have_numax = false, have_numin = false;
  int iarg = 4;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix grow " + key, error);
    if (key == "numax" || key == "numin") {
      const double nu = Luding::number(lmp, "Fix grow", key, arg[iarg + 1]);
      if (!(nu > 0.0 && nu < 1.0))
        error->all(FLERR, "Fix grow: {} {} must lie in (0, 1): it is a volume fraction", key,
                   arg[iarg + 1]);
      if (key == "numax") have_numax = true;
      else have_numin = true;
      target = nu;
    } else if (key == "every") {
      nevery = Luding::integer(lmp, "Fix grow", key, arg[iarg + 1]);
      if (nevery < 1) error->all(FLERR, "Fix grow: every {} must be a positive integer", arg[iarg + 1]);
    } else if (key == "region") {
      region_id = arg[iarg + 1];
    } else {
      error->all(FLERR, "Fix grow: unknown keyword {} (expected numax, numin, region or every)", key);
    }
    iarg += 2;
  }
  if (have_numax && have_numin)
    error->all(FLERR, "Fix grow: give numax (growth, RATE > 0) or numin (shrinking, RATE < 0), "
               "not both");
  if (have_numax && rate < 0.0)
    error->all(FLERR, "Fix grow: numax needs a positive RATE, got {}; a shrinking run stops "
               "with numin", arg[3]);
  if (have_numin && rate > 0.0)
    error->all(FLERR, "Fix grow: numin needs a negative RATE, got {}; a growing run stops "
               "with numax", arg[3]);

  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "Fix grow requires atom attributes radius and rmass (atom_style sphere 1)");
  // as for fix adapt: only a dynamic-radius atom style sends radius and mass
  // to the ghost atoms every step, so that contacts with ghosts see new sizes
  const AtomVec *avec = atom->avec;
  if (!has_field(avec->fields_comm, "radius") || !has_field(avec->fields_comm, "rmass") ||
      !has_field(avec->fields_comm_vel, "radius") || !has_field(avec->fields_comm_vel, "rmass"))
    error->all(FLERR, "Fix grow requires atom_style sphere 1: only with dynamic radii does LAMMPS "
               "send the new radii and masses to the ghost atoms every step");
  if (domain->dimension != 3)
    error->all(FLERR, "Fix grow requires a 3d simulation (it grows spheres)");
  if (!region_id.empty() && target <= 0.0)
    error->all(FLERR, "Fix grow: region {} needs numax or numin: the region is the container whose "
               "volume fraction they stop at", region_id);
  if (target > 0.0 && region_id.empty() && !(domain->xperiodic && domain->yperiodic && domain->zperiodic))
    error->all(FLERR, "Fix grow {} needs the particles' container: the volume fraction divides by the "
               "box volume, which is the container only in a box periodic in x, y and z; in a box "
               "with walls give 'region ID', a closed region the particles fill (for example the "
               "block between the walls)", have_numax ? "numax" : "numin");
  if (!region_id.empty()) region_volume = measure_region();

  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  force_reneighbor = 1;
  next_reneighbor = -1;

  width = 2;
  restart_width = 1;
  // densities are taken when the first run starts (or come from a restart file)
  create_rows();
}

/* ---------------------------------------------------------------------- */

FixGrow::~FixGrow()
{
  memory->destroy(xbuild);
}

/* ---------------------------------------------------------------------- */

int FixGrow::setmask()
{
  return POST_INTEGRATE | POST_NEIGHBOR;
}

/* ---------------------------------------------------------------------- */

void FixGrow::init()
{
  if (!region_id.empty()) region_volume = measure_region();
  dlog = rate * update->dt * nevery;
  set_densities();
  rebase();
  if (growing && target > 0.0 && reached(volume_fraction(), TARGET_SLACK)) {
    growing = 0;
    if (comm->me == 0)
      error->warning(FLERR, "Fix grow {}: the volume fraction {} is already at or beyond "
                     "{} {}: particles will not change size", id, volume_fraction(),
                     rate > 0.0 ? "numax" : "numin", target);
  }
}

/* ---------------------------------------------------------------------- */

void FixGrow::setup(int /*vflag*/)
{
  mmin_check = mminref * std::exp(3.0 * lnscale);
}

void FixGrow::setup_post_neighbor()
{
  record_build();
}

void FixGrow::post_neighbor()
{
  record_build();
}

/* ----------------------------------------------------------------------
   after the positions moved and before neighbor->decide(): grow, then make
   sure the neighbor list still holds every pair that can touch
------------------------------------------------------------------------- */

void FixGrow::post_integrate()
{
  if (growing && update->ntimestep % nevery == 0) grow_event();
  if (!have_build) next_reneighbor = update->ntimestep;
  else if (amaxref * std::exp(lnscale) > amax_build) check_neighbor_safety();
}

/* ---------------------------------------------------------------------- */

void FixGrow::reset_dt()
{
  // the step's growth factor changes: start a new segment where radii are now
  fold();
  dlog = rate * update->dt * nevery;
}

/* ---------------------------------------------------------------------- */

double FixGrow::compute_vector(int n)
{
  switch (n) {
    case 0:
      return volume_fraction();
    case 1:
      return 1.0 / volume_fraction() - 1.0;
    case 2:
      return count > 0 ? 2.0 * sumref * scale() / static_cast<double>(count) : 0.0;
    default:
      return growing ? 1.0 : 0.0;
  }
}

/* ----------------------------------------------------------------------
   extract("radius", itype): the largest radius particles of type itype
   reach at numax, for the pair cutoff (and so the ghost cutoff).  Collective:
   pair styles ask every fix on every rank from init_style().  Without numax
   (or when not growing) the current radii are all there is: nullptr.
------------------------------------------------------------------------- */

void *FixGrow::extract(const char *name, int &dim)
{
  if (strcmp(name, "radius") != 0) return nullptr;
  const int itype = dim;
  dim = 0;
  if (rate <= 0.0 || target <= 0.0 || !growing) return nullptr;

  const double *radius = atom->radius;
  const int *mask = atom->mask, *type = atom->type;
  double local[2] = {0.0, 0.0}, global[2];    // particle volume, largest radius of itype
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    local[0] += MY_4PI3 * radius[i] * radius[i] * radius[i];
    if (type[i] == itype) local[1] = std::max(local[1], radius[i]);
  }
  MPI_Allreduce(&local[0], &global[0], 1, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&local[1], &global[1], 1, MPI_DOUBLE, MPI_MAX, world);
  const double nu = global[0] / container();
  const double factor = (nu > 0.0 && nu < target) ? std::cbrt(target / nu) : 1.0;
  extract_radius = global[1] * factor;
  return &extract_radius;
}

/* ----------------------------------------------------------------------
   restart: global state (growing flag, with the rate and target it belongs
   to) and, per atom, the material density
------------------------------------------------------------------------- */

void FixGrow::write_restart(FILE *fp)
{
  const double list[3] = {static_cast<double>(growing), rate, target};
  if (comm->me == 0) {
    const int size = sizeof(list);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 3, fp);
  }
}

void FixGrow::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  // a fix redefined with another rate or target starts a new growth stage
  if (list[1] == rate && list[2] == target) growing = static_cast<int>(list[0]);
}

/* ----------------------------------------------------------------------
   xbuild is refreshed at every neighbor-list build, the only time atoms
   change places; rho and aref move with their atoms (FixAtomRows)
------------------------------------------------------------------------- */

void FixGrow::fresh_row(int i)
{
  // an atom the fix has not yet seen keeps its size until the next run starts
  rho(i) = -1.0;
  aref(i) = atom->radius[i];
}

double FixGrow::memory_usage()
{
  return FixAtomRows::memory_usage() + 3.0 * nmax_build * sizeof(double);
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   the volume the volume fraction divides by: the periodic box's, or that of
   the container region, which measure_region() counts once per run on the
   cell centres of a REGION_CELLS^3 grid over its bounding box (exact for a
   block, which fills its box; a z cylinder is counted 7.5e-5 small).
   Collective.
------------------------------------------------------------------------- */

double FixGrow::container() const
{
  return region_id.empty() ? domain->xprd * domain->yprd * domain->zprd : region_volume;
}

double FixGrow::measure_region()
{
  Region *region = domain->get_region_by_id(region_id);
  if (!region) error->all(FLERR, "Fix grow: region {} does not exist", region_id);
  if (region->dynamic || region->varshape)
    error->all(FLERR, "Fix grow: region {} moves or changes its shape; the container of a volume "
               "fraction must stay put (stop the growth with fix halt on a variable instead)", region_id);
  if (!region->bboxflag)
    error->all(FLERR, "Fix grow: region {} is not bounded (side out, or a plane): the container of a "
               "volume fraction must be closed", region_id);
  region->prematch();
  const double lo[3] = {region->extent_xlo, region->extent_ylo, region->extent_zlo};
  const double size[3] = {region->extent_xhi - lo[0], region->extent_yhi - lo[1],
                          region->extent_zhi - lo[2]};
  bigint local = 0, inside = 0;
  for (int i = comm->me; i < REGION_CELLS; i += comm->nprocs)
    for (int j = 0; j < REGION_CELLS; j++)
      for (int k = 0; k < REGION_CELLS; k++)
        local += region->match(lo[0] + (i + 0.5) * size[0] / REGION_CELLS,
                               lo[1] + (j + 0.5) * size[1] / REGION_CELLS,
                               lo[2] + (k + 0.5) * size[2] / REGION_CELLS);
  MPI_Allreduce(&local, &inside, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (inside == 0) error->all(FLERR, "Fix grow: region {} has no volume", region_id);
  const double cells = static_cast<double>(REGION_CELLS) * REGION_CELLS * REGION_CELLS;
  return size[0] * size[1] * size[2] * static_cast<double>(inside) / cells;
}

double FixGrow::scale() const
{
  return std::exp(lnscale);
}

double FixGrow::volume_fraction() const
{
  return volref * std::exp(3.0 * lnscale) / container();
}

bool FixGrow::reached(double nu, double slack) const
{
  return rate > 0.0 ? nu >= target * (1.0 - slack) : nu <= target * (1.0 + slack);
}

/* ----------------------------------------------------------------------
   rho = m / ((4/3) pi a^3) for group atoms not seen before; the density of
   each particle is then fixed, so polydisperse packings grow self-similarly
------------------------------------------------------------------------- */

void FixGrow::set_densities()
{
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  int bad = 0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit) || rho(i) >= 0.0) continue;
    if (radius[i] <= 0.0) bad = 1;
    else rho(i) = rmass[i] / (MY_4PI3 * radius[i] * radius[i] * radius[i]);
  }
  int anybad = 0;
  MPI_Allreduce(&bad, &anybad, 1, MPI_INT, MPI_MAX, world);
  if (anybad) error->all(FLERR, "Fix grow: every atom in group {} needs a positive radius",
                         group->names[igroup]);
}

/* ----------------------------------------------------------------------
   start a growth segment from the radii as they are (collective)
------------------------------------------------------------------------- */

void FixGrow::rebase()
{
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  double sum[2] = {0.0, 0.0}, gsum[2];
  double mx[2] = {0.0, 0.0}, gmx[2];    // largest radius in the group, and outside it
  double mmin = std::numeric_limits<double>::max();
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) {
      mx[1] = std::max(mx[1], radius[i]);
      continue;
    }
    aref(i) = radius[i];
    sum[0] += MY_4PI3 * radius[i] * radius[i] * radius[i];
    sum[1] += radius[i];
    mx[0] = std::max(mx[0], radius[i]);
    mmin = std::min(mmin, rmass[i]);
  }
  MPI_Allreduce(sum, gsum, 2, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(mx, gmx, 2, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&mmin, &mminref, 1, MPI_DOUBLE, MPI_MIN, world);
  volref = gsum[0];
  sumref = gsum[1];
  amaxref = gmx[0];
  aother = gmx[1];
  count = group->count(igroup);
  lnscale = 0.0;
  nevents = 0;
  mmin_check = mminref;
}

/* ----------------------------------------------------------------------
   start a new segment without communication: every reference scales by the
   same factor the radii did
------------------------------------------------------------------------- */

void FixGrow::fold()
{
  const double g = scale();
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && rho(i) >= 0.0) aref(i) = atom->radius[i];
  volref *= g * g * g;
  sumref *= g;
  amaxref *= g;
  mminref *= g * g * g;
  lnscale = 0.0;
  nevents = 0;
}

/* ---------------------------------------------------------------------- */

void FixGrow::apply()
{
  const double g = scale();
  double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit) || rho(i) < 0.0) continue;
    radius[i] = aref(i) * g;
    rmass[i] = rho(i) * MY_4PI3 * radius[i] * radius[i] * radius[i];
  }
}

/* ----------------------------------------------------------------------
   one growth event; the last one takes the partial factor that lands the
   volume fraction on the target
------------------------------------------------------------------------- */

void FixGrow::grow_event()
{
  nevents++;
  double s = static_cast<double>(nevents) * dlog;
  if (target > 0.0 && reached(volref * std::exp(3.0 * s) / container(), 0.0)) {
    s = std::log(target * container() / volref) / 3.0;
    growing = 0;
  }
  lnscale = s;
  apply();

  const double mmin = mminref * std::exp(3.0 * lnscale);
  if (!growing || std::fabs(mmin / mmin_check - 1.0) > MASS_CHECK_FRACTION) {
    notify_guards();
    mmin_check = mmin;
  }
  if (!growing && comm->me == 0)
    utils::logmesg(lmp, "Fix grow {}: volume fraction {:.12g} reached at step {}; sizes now "
                   "stay fixed\n", id, volume_fraction(), update->ntimestep);
}

/* ----------------------------------------------------------------------
   A pair enters the list when its gap is below the skin at a build.  Since
   then the gap shrank by at most (d_i + da_i) + (d_j + da_j), d the
   displacement and da the radius increase: rebuild before max (d + da)
   exceeds skin/2.  This also covers `neigh_modify check no` and large
   `every`, which would otherwise miss contacts that growth creates.
------------------------------------------------------------------------- */

double FixGrow::max_displacement_sq()
{
  double **x = atom->x;
  double dmaxsq = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    const double dx = x[i][0] - xbuild[i][0], dy = x[i][1] - xbuild[i][1],
                 dz = x[i][2] - xbuild[i][2];
    dmaxsq = std::max(dmaxsq, dx * dx + dy * dy + dz * dz);
  }
  return dmaxsq;
}

void FixGrow::check_neighbor_safety()
{
  const double dmaxsq = max_displacement_sq();
  double gdmaxsq;
  MPI_Allreduce(&dmaxsq, &gdmaxsq, 1, MPI_DOUBLE, MPI_MAX, world);
  const double da = amaxref * scale() - amax_build;
  if (std::sqrt(gdmaxsq) + da > 0.5 * neighbor->skin) next_reneighbor = update->ntimestep;
}

/* ----------------------------------------------------------------------
   at a build: remember positions and sizes, and make sure the list can hold
   every pair that may touch (its cutoff must cover the largest radius sum)
------------------------------------------------------------------------- */

void FixGrow::copy_build_positions()
{
  if (atom->nmax > nmax_build) {
    nmax_build = atom->nmax;
    memory->destroy(xbuild);
    memory->create(xbuild, nmax_build, 3, "fix_grow:xbuild");
  }
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; i++)
    for (int d = 0; d < 3; d++) xbuild[i][d] = x[i][d];
}

void FixGrow::record_build()
{
  copy_build_positions();
  have_build = true;
  amax_build = amaxref * scale();

  // without a pair style there are no contacts to miss
  if (!force->pair) return;
  const double allowed = neighbor->cutneighmax - neighbor->skin;
  const double needed = amax_build + std::max(amax_build, aother);
  if (needed > allowed * (1.0 + CUTOFF_SLACK))
    error->all(FLERR, "Fix grow: radius {:.6g} is beyond the pair cutoff ({:.6g} for a pair), "
               "contacts would be missed; {}", amax_build, allowed, cutoff_remedy());
}

// what sizes the cutoff for the final radius, in the box at hand
std::string FixGrow::cutoff_remedy() const
{
  const bool periodic = domain->xperiodic && domain->yperiodic && domain->zperiodic;
  if (target > 0.0) return "give the pair style a cutoff ('pair_coeff ... cutoff C') for the final radius";
  if (periodic) return "give numax so that the pair style sizes its cutoff for the final radius";
  return "give numax with 'region ID' (the particles' container) so that the pair style sizes its "
         "cutoff for the final radius, or a cutoff ('pair_coeff ... cutoff C')";
}

/* ----------------------------------------------------------------------
   sizes and masses changed: let the pair style and every fix whose time-step
   guard depends on the masses check again (pair luding, fix wall/luding;
   collective: every rank reaches here at the same step)
------------------------------------------------------------------------- */

void FixGrow::notify_guards()
{
  if (auto *pair = dynamic_cast<Luding::TimestepGuarded *>(force->pair_match("^luding", 0)))
    pair->check_timestep();
  for (auto *fix : modify->get_fix_list())
    if (auto *guarded = dynamic_cast<Luding::TimestepGuarded *>(fix)) guarded->check_timestep();
}
