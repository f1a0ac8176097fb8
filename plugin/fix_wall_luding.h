/* -*- c++ -*- ----------------------------------------------------------
   fix wall/luding: Luding's contact law between particles and a wall (plane,
   z cylinder or any region), the wall a sphere of infinite radius and mass.
   See docs/fix_wall_luding.rst.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_WALL_LUDING_H
#define LMP_FIX_WALL_LUDING_H

#include "fix_atom_rows.h"
#include "luding_clients.h"
#include "luding_model.h"
#include "luding_wall.h"

#include <array>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixWallLuding : public FixAtomRows, public Luding::TimestepGuarded {
 public:
  FixWallLuding(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void post_run() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double compute_vector(int) override;
  void reset_dt() override;
  // re-check the time step against the current masses; fixes that change masses call
  // this (collective)
  void check_timestep() override;

 protected:    // fix wall/luding/kk runs the planes and the cylinder on the device
  enum Style { XPLANE, YPLANE, ZPLANE, ZCYLINDER, REGION };
  Style wallstyle;
  int axis;    // normal of a plane, axis of the cylinder

  // one bound of a plane: none, a number, or an equal-style variable
  struct Bound {
    bool given = false;
    double value = 0.0;
    std::string variable;    // empty: a number
    int ivar = -1;
    double previous = 0.0;    // position at the last step, and the velocity of a variable
    double velocity = 0.0;    // wall from it (a backward difference over the step)
    bool known = false;       // previous holds a position
  };
  Bound lo, hi;
  double cylinder_radius;
  class Region *region;
  std::string region_id;
  bool region_motion_lost;    // the restart file did not hold this region's last displacement
  bool region_has_velocity;   // the region's velocity was computed at a step of this fix
  bool region_moving;         // the region moves (asked once per step, not per atom)
  // a moving region's transform this step: Region::surface() rotates the point and each contact
  // with a sine and cosine of its own (Region::rotate), a third of the drum's wall time
  struct RegionFrame {
    bool turn = false;
    double point[3] = {0.0, 0.0, 0.0}, moved_point[3] = {0.0, 0.0, 0.0};    // the rotation point, and displaced
    double back[3][3] = {}, forth[3][3] = {};    // the rotations by -theta and theta
    void take(const Region &r);
    void to_region(double *x) const;    // Region::inverse_transform
  } region_frame;
  int region_surface(const double *x, double cutoff);    // Region::surface() in region_frame
  // the region's displacement, angle and size one step before its last velocity update: with
  // the last ones (the region's own restart data) they give back its velocity, angular velocity,
  // rotation point and shape velocity exactly after a restart (Region::set_velocity recomputes
  // them); size_restart of Region is 5
  static constexpr int REGION_STATE = 5;
  double region_before[REGION_STATE];
  bool region_restored;       // region_before came from a restart file, not yet applied

  bool wiggle, shear;
  int motion_axis;
  double amplitude, period, vshear;
  bigint time_origin;

  // coefficients: one set for all types, or each type's own of pair_style luding; per type (its
  // blocks make its history layout), filled at init; a mixture takes a kernel per atom
  bool from_pair;
  Luding::Coeffs given_coeffs;
  int given_modes;
  Luding::Model model;

  // the options: from pair_style luding unless a keyword says otherwise
  Luding::GivenOptions given_options;
  Luding::Scheme scheme;

  // per atom (FixAtomRows' rows): nslot contact slots of SLOT doubles: wall id + 1 (0: free),
  // then the history; all of them go into restart files
  static constexpr int SLOT = Luding::WALL_SLOT;
  int nslot;
  void fresh_row(int i) override;

  // the wall's force, contact count and normal load this step (summed over ranks when asked)
  double wall_local[5] = {}, wall_total[5] = {};
  bool wall_summed;

  // the planes (or the cylinder) this step: position and velocity of each bound
  Luding::FlatWalls place_walls(bool advance);

  // the group's particles that may touch a wall before the next build (see build_candidates)
  bool use_candidates;               // keyword candidates yes|no
  std::vector<int> candidates;       // local indices, ascending
  bool candidates_valid;
  std::array<double, 4> built_at;    // the walls' position at the build (wall_position)
  double turn_reach;                 // a turning region: this rank's particles' farthest reach from its rotation point
  std::array<double, 4> wall_position(const Luding::FlatWalls &w) const;
  bool needs_new_candidates(const Luding::FlatWalls &w) const;
  void build_candidates(const Luding::FlatWalls &w);
  void place_bound(Bound &b, double offset, bool advance, double &position, double *velocity);
  int find_contacts(int i, const Luding::FlatWalls &w, Luding::WallHit *found);
  template <int MODES> void eval(const Luding::FlatWalls &walls, bool advance);
  void tally_walls(const Luding::WallTally &tally);
  void update_region_velocity(bool advance);
  void warn_if_nobody_inside();
  int parse_scheme_keyword(int iarg, int narg, char **arg);
};

}    // namespace LAMMPS_NS

#endif
