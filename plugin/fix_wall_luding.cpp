/* ----------------------------------------------------------------------
   fix wall/luding: Luding's contact law between particles and a wall.
   The wall is a sphere of infinite radius and mass (a12 = a_i, m12 = m_i,
   a'_ij = 2 a'_i), evaluated by the kernel of pair_style luding
   (luding_contact.h).  See docs/fix_wall_luding.rst.
------------------------------------------------------------------------- */

#include "fix_wall_luding.h"

#include "luding_coeffs.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "input.h"
#include "math_const.h"
#include "memory.h"
#include "neighbor.h"
#include "pair.h"
#include "region.h"
#include "update.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace Luding;

namespace {
const char *axis_name(int axis)
{
  return (axis == 0) ? "x" : (axis == 1) ? "y" : "z";
}

int parse_axis(Error *error, const char *keyword, const std::string &word)
{
  if (word == "x") return 0;
  if (word == "y") return 1;
  if (word == "z") return 2;
  error->all(FLERR, "fix wall/luding: {} direction must be x, y or z, got '{}'", keyword, word);
  return -1;
}
}    // namespace

/* ---------------------------------------------------------------------- */

FixWallLuding::FixWallLuding(LAMMPS *lmp, int narg, char **arg) :
    FixAtomRows(lmp, narg, arg), axis(0), cylinder_radius(0.0), region(nullptr), region_motion_lost(false), region_has_velocity(false), region_moving(false),
    region_before{0.0, 0.0, 0.0, 0.0, 0.0}, region_restored(false), wiggle(false), shear(false),
    motion_axis(0), amplitude(0.0), period(0.0), vshear(0.0), time_origin(0), from_pair(false),
    given_modes(0),
    model(Model::WALL,
          {"Fix wall/luding", "'spring_update before' (on this fix, or on pair_style luding, which it follows)",
           "'guard warn' on this fix", "wall contact evaluations had an overlap larger than the particle radius",
           "move the wall slower or lower the time step"}),
    scheme{0.0, false, false}, nslot(0), wall_summed(false),
    use_candidates(true), candidates_valid(false), built_at{0.0, 0.0, 0.0, 0.0}, turn_reach(0.0)
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Fix wall/luding requires atom style sphere (radius, rmass, omega, torque)");
  if (narg < 5) utils::missing_cmd_args(FLERR, "fix wall/luding", error);

  int iarg = 3;
  const std::string first = arg[iarg];
  if (first == "pair") {
    from_pair = true;
    iarg++;
  } else if (is_block(first)) {
    iarg = model.read_blocks(lmp, "fix wall/luding", narg, arg, iarg, true, given_coeffs, given_modes);
    if (given_coeffs.cutoff != 0.0)
      error->all(FLERR, "fix wall/luding: the cutoff block has no meaning for a wall");
  } else {
    error->all(FLERR, "fix wall/luding: expected the coefficient blocks (normal ...) or 'pair', got '{}'",
               first);
  }

  if (iarg >= narg) error->all(FLERR, "fix wall/luding: a wall style is required (xplane, yplane, "
                               "zplane, zcylinder or region)");
  const std::string style = arg[iarg];
  auto parse_bound = [&](const char *word, const char *name, Bound &b) {
    const std::string text = word;
    if (text == "NULL") return;
    b.given = true;
    if (utils::strmatch(text, "^v_")) b.variable = text.substr(2);
    else b.value = number(lmp, "fix wall/luding " + style, name, word);
  };
  if (style == "xplane" || style == "yplane" || style == "zplane") {
    if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "fix wall/luding " + style, error);
    wallstyle = (style == "xplane") ? XPLANE : (style == "yplane") ? YPLANE : ZPLANE;
    axis = static_cast<int>(wallstyle);
    parse_bound(arg[iarg + 1], "lo", lo);
    parse_bound(arg[iarg + 2], "hi", hi);
    if (!lo.given && !hi.given)
      error->all(FLERR, "fix wall/luding {}: lo and hi are both NULL: no wall", style);
    if (lo.given && hi.given && lo.variable.empty() && hi.variable.empty() && lo.value >= hi.value)
      error->all(FLERR, "fix wall/luding {}: lo {} must be below hi {}", style, lo.value, hi.value);
    nslot = 2;
    iarg += 3;
  } else if (style == "zcylinder") {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix wall/luding zcylinder", error);
    wallstyle = ZCYLINDER;
    axis = 2;
    cylinder_radius = number(lmp, "fix wall/luding zcylinder", "radius", arg[iarg + 1]);
    if (cylinder_radius <= 0.0)
      error->all(FLERR, "fix wall/luding zcylinder: radius must be > 0, got {}", cylinder_radius);
    nslot = 1;
    iarg += 2;
  } else if (style == "region") {
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix wall/luding region", error);
    wallstyle = REGION;
    region_id = arg[iarg + 1];
    region = domain->get_region_by_id(region_id);
    if (!region) error->all(FLERR, "fix wall/luding: region {} does not exist", region_id);
    nslot = region->tmax;
    iarg += 2;
  } else {
    error->all(FLERR, "fix wall/luding: unknown wall style '{}' (expected xplane, yplane, zplane, "
               "zcylinder or region)", style);
  }

  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key == "wiggle") {
      if (iarg + 4 > narg) utils::missing_cmd_args(FLERR, "fix wall/luding wiggle", error);
      motion_axis = parse_axis(error, "wiggle", arg[iarg + 1]);
      amplitude = number(lmp, "fix wall/luding wiggle", "amplitude", arg[iarg + 2]);
      period = number(lmp, "fix wall/luding wiggle", "period", arg[iarg + 3]);
      if (period <= 0.0) error->all(FLERR, "fix wall/luding: wiggle period must be > 0, got {}", period);
      wiggle = true;
      iarg += 4;
    } else if (key == "shear") {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "fix wall/luding shear", error);
      motion_axis = parse_axis(error, "shear", arg[iarg + 1]);
      vshear = number(lmp, "fix wall/luding shear", "velocity", arg[iarg + 2]);
      shear = true;
      iarg += 3;
    } else {
      iarg = parse_scheme_keyword(iarg, narg, arg);
    }
  }

  if (wallstyle != ZCYLINDER && wallstyle != REGION && domain->periodicity[axis])
    error->all(FLERR, "fix wall/luding: {} wall in the periodic dimension {}", style, axis_name(axis));
  if (wallstyle == ZCYLINDER && (domain->xperiodic || domain->yperiodic))
    error->all(FLERR, "fix wall/luding: zcylinder needs x and y non-periodic");
  if (wiggle && shear) error->all(FLERR, "fix wall/luding: wiggle and shear cannot be combined");
  if ((wiggle || shear) && wallstyle == REGION)
    error->all(FLERR, "fix wall/luding: wiggle and shear are for planes and zcylinder; move a region "
               "with 'region ... move' or 'rotate' instead");
  if (wiggle && motion_axis != axis)
    error->all(FLERR, "fix wall/luding: wiggle must be along the wall's {} axis, got {}",
               axis_name(axis), axis_name(motion_axis));
  if (shear && wallstyle != ZCYLINDER && motion_axis == axis)
    error->all(FLERR, "fix wall/luding: shear must be in the plane of the wall, not along its "
               "normal {}", axis_name(axis));
  if (wallstyle != REGION && (wiggle || shear) && (!lo.variable.empty() || !hi.variable.empty()))
    error->all(FLERR, "fix wall/luding: a wall placed by a variable cannot also wiggle or shear");

  vector_flag = 1;
  size_vector = 5;
  global_freq = 1;
  extvector = 1;
  restart_global = 1;
  time_origin = update->ntimestep;

  width = restart_width = nslot * SLOT;
  create_rows();
}

int FixWallLuding::parse_scheme_keyword(int iarg, int narg, char **arg)
{
  if (read_option(lmp, "fix wall/luding", narg, arg, iarg, given_options)) return iarg + 2;
  const std::string key = arg[iarg];
  if (key != "candidates")
    error->all(FLERR, "fix wall/luding: unknown keyword '{}' (expected wiggle, shear, coulomb, "
               "spring_update, guard or candidates)", key);
  if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix wall/luding candidates", error);
  use_candidates = first_of(lmp, "fix wall/luding", key, arg[iarg + 1], "yes", "no");
  return iarg + 2;
}

int FixWallLuding::setmask()
{
  return POST_FORCE;
}

/* ----------------------------------------------------------------------
   the coefficients per type and the scheme: given here, or pair_style luding's
------------------------------------------------------------------------- */

void FixWallLuding::init()
{
  Pair *pair = force->pair_match("^luding", 0);
  int dim;
  const auto *pair_model = pair ? static_cast<const Model *>(pair->extract("luding/model", dim)) : nullptr;
  if (from_pair && !pair_model)
    error->all(FLERR, "fix wall/luding pair: needs pair_style luding (or luding/omp) for the coefficients");

  // each type against the wall as its own contact of pair_style luding (its blocks too), or the
  // blocks given here
  const int ntypes = atom->ntypes;
  auto pair_has = [&](int t) { return !pair_model->modes.empty() && pair_model->modes[pair_model->kind(t, t)] >= 0; };
  model.assign(ntypes);
  for (int t = 1; t <= ntypes; t++) {
    if (!from_pair) {
      model.coeffs[t] = given_coeffs;
      model.modes[t] = given_modes;
    } else if (pair_has(t)) {
      model.coeffs[t] = pair_model->coeffs[pair_model->kind(t, t)];
      model.modes[t] = pair_model->modes[pair_model->kind(t, t)];
    }
  }
  if (from_pair) {
    // every type of the group that is present needs its own coefficients
    const std::vector<double> present = smallest_masses(lmp, groupbit);
    for (int t = 1; t <= ntypes; t++) {
      if (present[t] == 0.0) continue;
      if (!pair_has(t))
        error->all(FLERR, "fix wall/luding pair: pair_style luding has no coefficients for type {} {}", t, t);
      check_plastic_depth(lmp, fmt::format("fix wall/luding pair (type {} {} of pair_style luding)", t, t),
                          model.coeffs[t], PLASTIC_DEPTH_MAX_WALL, "against a wall");
    }
  }
  model.summarize();
  model.report_kernel(lmp);

  // the options follow the pair style unless this fix says otherwise
  const Options of_pair = pair_model ? pair_model->options : Options();
  model.options = given_options.over(of_pair);
  if (pair_model && comm->me == 0 &&
      (model.options.spring_first != of_pair.spring_first || model.options.coulomb_net != of_pair.coulomb_net))
    error->warning(FLERR, "fix wall/luding: the wall contacts use spring_update {} and coulomb {}, "
                   "pair_style luding uses {} and {}", model.options.spring_first ? "before" : "after",
                   model.options.coulomb_net ? "net" : "repulsive", of_pair.spring_first ? "before" : "after",
                   of_pair.coulomb_net ? "net" : "repulsive");
  scheme = Scheme{update->dt, model.options.spring_first, model.options.coulomb_net};

  // a contact's history is laid out by its type's modes: with others it means nothing
  const std::string changed = model.changed_layout();
  if (!changed.empty()) {
    if (comm->me == 0)
      error->warning(FLERR, "fix wall/luding: the blocks changed between runs ({}): all wall contacts "
                     "start again without history", changed);
    for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
  }
  model.keep_layout();

  for (Bound *b : {&lo, &hi}) {
    if (b->variable.empty()) continue;
    b->ivar = input->variable->find(b->variable.c_str());
    if (b->ivar < 0) error->all(FLERR, "fix wall/luding: variable {} does not exist", b->variable);
    if (!input->variable->equalstyle(b->ivar))
      error->all(FLERR, "fix wall/luding: variable {} is not equal-style", b->variable);
  }
  if (wallstyle == REGION) {
    auto *now = domain->get_region_by_id(region_id);
    if (!now) error->all(FLERR, "fix wall/luding: region {} does not exist", region_id);
    if (now->tmax != nslot)
      error->all(FLERR, "fix wall/luding: region {} changed its number of surfaces", region_id);
    // a region's velocity is the difference of its displacement over a step: start it again
    // only for a new region, or one the restart file did not describe
    if (now != region || region_motion_lost) {
      if (comm->me == 0 && now->dynamic_check())
        error->warning(FLERR, "fix wall/luding: region {} is new or not in the restart file: its "
                       "velocity starts from rest", region_id);
      now->reset_vel();
      region_has_velocity = false;
      region_restored = false;
    }
    region = now;
    region_motion_lost = false;
  }
}

void FixWallLuding::setup(int vflag)
{
  model.start_run();
  check_timestep();
  if (region) warn_if_nobody_inside();
  post_force(vflag);
}

/* ----------------------------------------------------------------------
   A region wall acts on the particles inside the region (its side): with the
   other side given by mistake it acts on none, silently.  Say so when particles
   of the group exist and none is on the wall's side.
------------------------------------------------------------------------- */

void FixWallLuding::warn_if_nobody_inside()
{
  region->prematch();
  double **x = atom->x;
  bigint counts[2] = {0, 0}, total[2];    // in the group, and of them inside the region
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    counts[0]++;
    if (region->match(x[i][0], x[i][1], x[i][2])) counts[1]++;
  }
  MPI_Allreduce(counts, total, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  if (total[0] > 0 && total[1] == 0 && comm->me == 0)
    error->warning(FLERR, "Fix wall/luding: none of the {} particles of group {} is inside region {} "
                   "(side {}): the wall acts on particles inside the region only; is the region's "
                   "side the right one?", total[0], group->names[igroup], region_id,
                   region->interior ? "in" : "out");
}

void FixWallLuding::reset_dt()
{
  scheme.dt = update->dt;
  check_timestep();
}

/* ----------------------------------------------------------------------
   Time-step guard (luding_guard.h) for each type's contact with the wall,
   on the lightest particle of the type in the group (the wall's mass is
   infinite: m12 = m, and the lever a'_ij = 2a').
------------------------------------------------------------------------- */

void FixWallLuding::check_timestep()
{
  model.check_timestep(lmp, groupbit, update->dt);
}

/* ----------------------------------------------------------------------
   wall positions and velocities this step
------------------------------------------------------------------------- */

void FixWallLuding::place_bound(Bound &b, double offset, bool advance, double &position, double *velocity)
{
  for (int d = 0; d < 3; d++) velocity[d] = 0.0;
  if (!b.given) return;
  if (b.variable.empty()) {
    position = b.value + offset;
    return;
  }
  position = input->variable->compute_equal(b.ivar);
  // a backward difference: exact for a wall at constant speed; the set-up force
  // (which advances nothing) reuses the last step's velocity
  if (advance) {
    b.velocity = b.known ? (position - b.previous) / update->dt : 0.0;
    b.previous = position;
    b.known = true;
  } else if (!b.known) {
    b.previous = position;    // the first run's set-up: the first step's velocity is exact
    b.known = true;
  }
  velocity[axis] = b.velocity;
}

FlatWalls FixWallLuding::place_walls(bool advance)
{
  FlatWalls w{wallstyle == ZCYLINDER, axis, lo.given, hi.given, 0.0, 0.0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0},
              cylinder_radius, 0.0};
  // shear x or y turns the cylinder about z with surface speed vshear
  if (wallstyle == ZCYLINDER && shear && motion_axis != 2) w.v_turn = vshear;
  double offset = 0.0, v[3] = {0.0, 0.0, 0.0};
  if (wiggle) {
    // the wall moves by A (1 - cos(omega t)) and starts at rest, as fix wall/gran's
    const double omega = MathConst::MY_2PI / period;
    const double phase = omega * static_cast<double>(update->ntimestep - time_origin) * update->dt;
    offset = amplitude * (1.0 - std::cos(phase));
    v[motion_axis] = amplitude * omega * std::sin(phase);
  } else if (shear) {
    v[motion_axis] = vshear;
  }
  place_bound(lo, offset, advance, w.lo, w.v_lo);
  place_bound(hi, offset, advance, w.hi, w.v_hi);
  for (int d = 0; d < 3; d++) {
    w.v_lo[d] += v[d];
    w.v_hi[d] += v[d];
  }
  return w;
}

/* ----------------------------------------------------------------------
   the walls particle i touches: at most nslot
------------------------------------------------------------------------- */

int FixWallLuding::find_contacts(int i, const FlatWalls &w, WallHit *found)
{
  const double *x = atom->x[i];
  const double radius = atom->radius[i];
  if (wallstyle != REGION) return flat_hits(w, x, radius, found);
  // Region::surface() finds no contact on the other side of its surface (its surface_interior and
  // surface_exterior each find none there; Region::surface says so for open regions): no match()
  // first, which would transform x once more
  const int nc = region_surface(x, radius);
  if (nc > nslot) error->one(FLERR, "fix wall/luding: a particle touches {} surfaces of region {} "
                             "(at most {} expected)", nc, region_id, nslot);
  int nfound = 0;
  for (int ic = 0; ic < nc; ic++) {
    const Region::Contact &rc = region->contact[ic];
    if (rc.r <= 0.0) continue;
    WallHit &hit = found[nfound++];
    hit.id = rc.iwall;
    hit.distance = rc.r;
    const double n[3] = {rc.delx / rc.r, rc.dely / rc.r, rc.delz / rc.r};
    for (int d = 0; d < 3; d++) {
      hit.n[d] = n[d];
      hit.v[d] = 0.0;
    }
    if (region_moving) region->velocity_contact(hit.v, atom->x[i], ic);
  }
  return nfound;
}

/* ---------------------------------------------------------------------- */

void FixWallLuding::post_force(int /*vflag*/)
{
  // the set-up force evaluation must not advance the history
  const bool advance = !update->setupflag;
  scheme.dt = update->dt;
  if (region) update_region_velocity(advance);
  const FlatWalls walls = place_walls(advance);
  if (use_candidates && needs_new_candidates(walls)) build_candidates(walls);
  model.dispatch([&](auto m) { eval<decltype(m)::value>(walls, advance); });
}

/* ----------------------------------------------------------------------
   Candidates: the group's particles within the skin of a wall (or holding a
   wall contact), the only ones asked between builds.  Between neighbor-list
   builds a particle moves less than half the skin (fix grow counts its growth
   in), so a list that is rebuilt with the neighbor lists, and when the walls
   moved by more than half the skin since, holds every particle that can touch
   a wall.  A region whose shape changes is asked for every particle.
------------------------------------------------------------------------- */

std::array<double, 4> FixWallLuding::wall_position(const FlatWalls &w) const
{
  if (wallstyle == REGION) return {region->dx, region->dy, region->dz, region->theta};
  if (wallstyle == ZCYLINDER) return {0.0, 0.0, 0.0, 0.0};    // a wiggle along z or a shear leaves it
  return {w.lo, w.hi, 0.0, 0.0};
}

bool FixWallLuding::needs_new_candidates(const FlatWalls &w) const
{
  if (!candidates_valid || neighbor->ago == 0) return true;
  if (wallstyle == REGION && region->varshape) return true;
  const auto now = wall_position(w);
  double moved;
  if (wallstyle == REGION) {
    // a turn by dtheta moves a surface point by at most dtheta times its distance from the axis;
    // the points that matter lie within reach of this rank's particles (turn_reach)
    double shift2 = 0.0;
    for (int d = 0; d < 3; d++) shift2 += (now[d] - built_at[d]) * (now[d] - built_at[d]);
    moved = std::sqrt(shift2) + std::fabs(now[3] - built_at[3]) * turn_reach;
  } else {
    moved = std::max(std::fabs(now[0] - built_at[0]), std::fabs(now[1] - built_at[1]));
  }
  return moved > 0.5 * neighbor->skin;
}

void FixWallLuding::build_candidates(const FlatWalls &w)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const double skin = neighbor->skin;
  candidates.clear();
  turn_reach = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double reach = radius[i] + skin;
    if (wallstyle == REGION && region->rotateflag) {
      // the distance from the rotation point bounds that from the axis; until the next build a
      // particle moves by less than half the skin
      const double *p = region->rpoint;
      const double dx = x[i][0] - p[0], dy = x[i][1] - p[1], dz = x[i][2] - p[2];
      turn_reach = std::max(turn_reach, std::sqrt(dx * dx + dy * dy + dz * dz) + reach + skin);
    }
    bool near = false;
    if (wallstyle == REGION) {
      near = region_surface(x[i], reach) > 0;
    } else if (wallstyle == ZCYLINDER) {
      near = cylinder_radius - std::sqrt(x[i][0] * x[i][0] + x[i][1] * x[i][1]) < reach;
    } else {
      near = (lo.given && x[i][axis] - w.lo < reach) || (hi.given && w.hi - x[i][axis] < reach);
    }
    // a particle with a wall history is asked until it lets go (as without candidates)
    for (int k = 0; k < nslot && !near; k++) near = rows[i][k * SLOT] != 0.0;
    if (near) candidates.push_back(i);
  }
  built_at = wall_position(w);
  candidates_valid = true;
}

/* ----------------------------------------------------------------------
   Region::surface() with the region's displacement and turn of this step
   taken once (RegionFrame): the same contacts, to round-off
------------------------------------------------------------------------- */

namespace {
// Region keeps its rotation point and axis protected; a class derived from it may name them
// as pointers to members
struct RegionAxis : Region {
  static const double *point_of(const Region &r) { return r.*(&RegionAxis::point); }
  static const double *axis_of(const Region &r) { return r.*(&RegionAxis::runit); }
};

// the rotation by angle about the unit vector u (Rodrigues): cos I + sin [u]x + (1 - cos) u u^T
void rotation(const double *u, double angle, double (&m)[3][3])
{
  const double c = std::cos(angle), s = std::sin(angle);
  const double cross[3][3] = {{0.0, -u[2], u[1]}, {u[2], 0.0, -u[0]}, {-u[1], u[0], 0.0}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) m[i][j] = (i == j ? c : 0.0) + s * cross[i][j] + (1.0 - c) * u[i] * u[j];
}

void apply(const double (&m)[3][3], double &x, double &y, double &z)
{
  const double v[3] = {x, y, z};
  x = m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2];
  y = m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2];
  z = m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2];
}
}    // namespace

void FixWallLuding::RegionFrame::take(const Region &r)
{
  static constexpr double origin[3] = {0.0, 0.0, 0.0};
  turn = r.rotateflag;
  const double *p = turn ? RegionAxis::point_of(r) : origin;    // Region sets its point for a turn only
  const double moved[3] = {r.dx, r.dy, r.dz};                    // 0 for a region that does not move
  std::copy(p, p + 3, point);
  for (int d = 0; d < 3; d++) moved_point[d] = p[d] + moved[d];
  if (!turn) return;
  rotation(RegionAxis::axis_of(r), -r.theta, back);
  rotation(RegionAxis::axis_of(r), r.theta, forth);
}

void FixWallLuding::RegionFrame::to_region(double *x) const
{
  // undisplace, then unturn about the point (Region::inverse_transform)
  double d[3] = {x[0] - moved_point[0], x[1] - moved_point[1], x[2] - moved_point[2]};
  if (turn) apply(back, d[0], d[1], d[2]);
  for (int k = 0; k < 3; k++) x[k] = point[k] + d[k];
}

int FixWallLuding::region_surface(const double *x, double cutoff)
{
  if (!region->dynamic) return region->surface(x[0], x[1], x[2], cutoff);
  double xnear[3] = {x[0], x[1], x[2]};
  region_frame.to_region(xnear);
  // an open region asks both sides: one of them finds nothing
  int nc = 0;
  if (region->openflag || region->interior) nc += region->surface_interior(xnear, cutoff);
  if (region->openflag || !region->interior) nc += region->surface_exterior(xnear, cutoff);
  // the vector from the surface to the particle turns with the region (a displacement leaves it)
  if (region_frame.turn)
    for (Region::Contact *c = region->contact; c < region->contact + nc; c++)
      apply(region_frame.forth, c->delx, c->dely, c->delz);
  return nc;
}

/* ----------------------------------------------------------------------
   A region's velocity is the difference of its displacement (and angle, and size) over the
   last step (Region::set_velocity).  A step advances it; the set-up force of a later run
   reuses the last one (a run's init would otherwise make it zero there); after a restart the
   state one step before the file's is put back, so that the region computes the velocity it
   had when the file was written.
------------------------------------------------------------------------- */

void FixWallLuding::update_region_velocity(bool advance)
{
  region->prematch();
  region_frame.take(*region);
  region_moving = region->dynamic_check();
  if (!region_moving) return;
  if (region_restored) {
    memcpy(region->prev, region_before, sizeof(region_before));
    region->vel_timestep = -1;
    region->set_velocity();
    region_restored = false;
  } else if (!region_has_velocity) {
    // from rest: a first update takes the displacement as it is now, a second one the velocity
    // (a single one would take the whole displacement since the origin as one step's)
    region->set_velocity();
    region->vel_timestep = -1;
    memcpy(region_before, region->prev, sizeof(region_before));
    region->set_velocity();
  } else if (advance) {
    // another fix may have advanced the region this step: then its state before is gone
    if (region->vel_timestep != update->ntimestep) memcpy(region_before, region->prev, sizeof(region_before));
    region->set_velocity();
  }
  region_has_velocity = true;
}

template <int MODES> void FixWallLuding::eval(const FlatWalls &walls, bool advance)
{
  double **f = atom->f, **torque = atom->torque, **v = atom->v, **omega = atom->omega;
  const double *radius = atom->radius;
  const int *mask = atom->mask, *type = atom->type;

  WallTally tally{{0.0, 0.0, 0.0}, 0.0, 0, 0, 0.0, false};
  std::vector<WallHit> found(nslot);
  const int n = use_candidates ? static_cast<int>(candidates.size()) : atom->nlocal;
  for (int k = 0; k < n; k++) {
    const int i = use_candidates ? candidates[k] : k;
    if (!(mask[i] & groupbit)) continue;
    const int nfound = find_contacts(i, walls, found.data());
    wall_contacts<MODES>(model.modes[type[i]], model.coeffs[type[i]], found.data(), nfound, rows[i], nslot, v[i],
                         omega[i], radius[i], scheme, advance, f[i], torque[i], tally);
    if (tally.full) error->one(FLERR, "fix wall/luding: no free contact slot for atom {}", atom->tag[i]);
  }
  tally_walls(tally);
}

// this step's wall force and contact count (compute_vector), and its deep overlaps
void FixWallLuding::tally_walls(const WallTally &tally)
{
  for (int d = 0; d < 3; d++) wall_local[d] = tally.force[d];
  wall_local[3] = tally.contacts;
  wall_local[4] = tally.normal;
  wall_summed = false;
  model.add_overlaps(tally.deep, tally.deepest);
}

void FixWallLuding::post_run()
{
  model.report_overlaps(lmp);
}

double FixWallLuding::compute_vector(int n)
{
  if (!wall_summed) {
    MPI_Allreduce(wall_local, wall_total, 5, MPI_DOUBLE, MPI_SUM, world);
    wall_summed = true;
  }
  return wall_total[n];
}

/* ----------------------------------------------------------------------
   per-atom contact slots
------------------------------------------------------------------------- */

void FixWallLuding::fresh_row(int i)
{
  std::fill(rows[i], rows[i] + width, 0.0);
}

/* ----------------------------------------------------------------------
   global restart: a format word, the state of variable walls, the origin of a
   wiggle, a moving region's state one step before the last, the history
   layout of each type (its modes), then the region's own restart data (its
   last displacement).  Files of the earlier layout (no format word: their
   first value is the one history layout of all types, >= 0) are read, but a
   moving region in them starts again from rest.
------------------------------------------------------------------------- */

namespace {
constexpr double WALL_RESTART_FORMAT = -20261217.0;
constexpr int WALL_RESTART_HEAD = 14;            // values before the per-type layouts
constexpr int WALL_RESTART_VALUES_BEFORE = 10;   // the earlier layout, before the region's data
}    // namespace

void FixWallLuding::write_restart(FILE *fp)
{
  std::vector<double> values = {WALL_RESTART_FORMAT, lo.previous, lo.velocity, lo.known ? 1.0 : 0.0,
                                hi.previous, hi.velocity, hi.known ? 1.0 : 0.0,
                                static_cast<double>(time_origin), static_cast<double>(atom->ntypes)};
  values.insert(values.end(), region_before, region_before + REGION_STATE);
  for (int t = 1; t <= atom->ntypes; t++)
    values.push_back(model.stored_layout.empty() ? -1.0 : static_cast<double>(model.stored_layout[t]));
  int region_size = 0;
  if (region) region->length_restart_string(region_size);
  const int size = values.size() * sizeof(double) + region_size;
  if (comm->me == 0) {
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(values.data(), sizeof(double), values.size(), fp);
    if (region) region->write_restart(fp);    // its last displacement, for its velocity
  }
}

void FixWallLuding::restart(char *buf)
{
  auto value = [&](int k) {
    double v;
    memcpy(&v, buf + k * sizeof(double), sizeof(double));
    return v;
  };
  const bool current = value(0) == WALL_RESTART_FORMAT;
  const int b = 1;    // the bounds' state: after the format word, or the earlier layout's one layout
  lo.previous = value(b);
  lo.velocity = value(b + 1);
  lo.known = value(b + 2) != 0.0;
  hi.previous = value(b + 3);
  hi.velocity = value(b + 4);
  hi.known = value(b + 5) != 0.0;
  const int ntypes = atom->ntypes;
  int nvalues = WALL_RESTART_VALUES_BEFORE;
  if (current) {
    time_origin = static_cast<bigint>(value(7));
    for (int k = 0; k < REGION_STATE; k++) region_before[k] = value(9 + k);
    const int nfile = static_cast<int>(value(8));
    if (nfile != ntypes)
      error->all(FLERR, "fix wall/luding: the restart file has {} atom types, this run {}", nfile, ntypes);
    model.stored_layout.assign(ntypes + 1, -1);
    for (int t = 1; t <= ntypes; t++) model.stored_layout[t] = static_cast<int>(value(WALL_RESTART_HEAD + t - 1));
    nvalues = WALL_RESTART_HEAD + ntypes;
  } else {
    model.stored_layout.assign(ntypes + 1, static_cast<int>(value(0)));
    model.stored_layout[0] = -1;
  }
  // a file written before any run holds no layout: nothing stored to misread
  if (*std::max_element(model.stored_layout.begin(), model.stored_layout.end()) < 0) model.stored_layout.clear();
  int offset = nvalues * sizeof(double);
  if (region && (!region->restart(buf, offset) || !current)) region_motion_lost = true;
  region_restored = region && !region_motion_lost;
}
