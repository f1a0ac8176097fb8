/* ----------------------------------------------------------------------
   The time-step guard of Luding's contact law, shared by pair_style luding
   and fix wall/luding.  See docs/pair_luding.rst.
------------------------------------------------------------------------- */

#include "luding_guard.h"

#include "comm.h"
#include "error.h"
#include "lammps.h"
#include "math_const.h"
#include "update.h"
#include "utils.h"

#include <limits>

using namespace LAMMPS_NS;
using namespace Luding;
using MathConst::MY_2PI;

namespace {
// a time step above this fraction of the shortest contact period earns a warning
constexpr double PERIOD_FRACTION_WARN = 1.0 / 20.0;
// ... and so does one above this fraction of a mode's stability limit
constexpr double STABLE_FRACTION_WARN = 0.9;

const char *mode_name(int mode)
{
  switch (mode) {
    case ADHESIVE: return "adhesive branch of the normal";
    case SLIDE: return "tangential";
    case ROLL: return "rolling";
    case TWIST: return "twisting";
    default: return "normal";
  }
}

// the coefficient block that holds a mode's viscosity
const char *block_name(int mode)
{
  return (mode == SLIDE) ? "tangential" : (mode == ROLL) ? "rolling" : (mode == TWIST) ? "twisting" : "normal";
}

bool is_friction(int mode)
{
  return (mode & (SLIDE | ROLL | TWIST)) != 0;
}

/* ----------------------------------------------------------------------
   The ways out of an unstable mode at this dt.  With x = omega0 dt / 2 the
   step is stable for 0 <= z < (1 - x^2) / (2 x), z the damping ratio left
   after the spring lag (zeta - x when lagged): a viscosity gamma = 2 zeta
   omega0 / inv_mass in that window helps where x < 1; the adhesive branch has
   no viscosity of its own.
------------------------------------------------------------------------- */

std::string remedies(const GuardStyle &who, const Oscillator &o, double dt, bool spring_first)
{
  const bool lagged = is_friction(o.mode) && !spring_first;
  std::vector<std::string> ways;
  if (lagged)
    ways.push_back(fmt::format("{} (stable below dt = {:.4g})", who.spring_before,
                               stable_step(o.omega0, o.zeta, false)));
  const double x = 0.5 * o.omega0 * dt;
  if (o.mode != ADHESIVE && x < 1.0) {
    const double zeta_lo = lagged ? x : 0.0;
    const double zeta_hi = zeta_lo + (1.0 - x * x) / (2.0 * x);
    const double to_gamma = 2.0 * o.omega0 / o.inv_mass;
    ways.push_back(fmt::format("a {} viscosity gamma {} {:.4g} (now {:.4g})", block_name(o.mode),
                               (o.zeta < zeta_lo) ? "above" : "below",
                               to_gamma * ((o.zeta < zeta_lo) ? zeta_lo : zeta_hi), to_gamma * o.zeta));
  }
  if (o.mode == ADHESIVE) ways.emplace_back("kc no larger than k2");
  const double dt_stable = stable_step(o.omega0, o.zeta, lagged);
  if (dt_stable > 0.0) ways.push_back(fmt::format("a timestep below {:.4g}", dt_stable));
  ways.push_back(who.guard_warn + " to run anyway");
  std::string text = ways.front();
  for (std::size_t k = 1; k < ways.size(); k++) text += ((k + 1 == ways.size()) ? ", or " : ", ") + ways[k];
  return text;
}
}    // namespace

void Luding::add_oscillators(const Coeffs &c, int modes, const ModeMasses &m, const std::string &where,
                             std::vector<Oscillator> &out)
{
  const struct { int mode; double k, gamma, inv_mass; } springs[] = {
      {0, c.k2, c.gamma_n, m.normal},
      {ADHESIVE, c.kc, 0.0, m.normal},
      {SLIDE, c.slide.k, c.slide.gamma, m.sliding},
      {ROLL, c.roll.k, c.roll.gamma, m.rolling},
      {TWIST, c.twist.k, c.twist.gamma, m.rolling}};
  for (const auto &s : springs) {
    // the adhesive branch is stiffer than the k2 oscillation only when kc > k2
    if (s.mode == ADHESIVE ? s.k <= c.k2 : (s.mode && !(modes & s.mode))) continue;
    const double omega0 = std::sqrt(s.k * s.inv_mass);
    out.push_back({s.mode, where, omega0, 0.5 * s.gamma * s.inv_mass / omega0, s.inv_mass});
  }
}

double Luding::contact_time(const std::vector<Oscillator> &modes)
{
  double shortest = std::numeric_limits<double>::infinity();
  for (const auto &o : modes)
    if (o.mode == 0 && o.zeta < 1.0)
      shortest = std::min(shortest, MathConst::MY_PI / (o.omega0 * std::sqrt(1.0 - o.zeta * o.zeta)));
  return shortest;
}

void Luding::check_timestep(LAMMPS *lmp, const GuardStyle &who, const std::vector<Oscillator> &modes,
                            double dt, bool spring_first, bool guard_stops, std::string &last_message)
{
  double worst_ratio = 0.0;    // dt over its stability limit
  double shortest_period = std::numeric_limits<double>::max();
  std::string worst, way_out, overdamped, lag_note;
  for (const auto &o : modes) {
    const bool lagged = is_friction(o.mode) && !spring_first;
    const double dt_stable = stable_step(o.omega0, o.zeta, lagged);
    const double period = MY_2PI / o.omega0;
    const double ratio = (dt_stable > 0.0) ? dt / dt_stable : std::numeric_limits<double>::infinity();
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      worst = fmt::format("{} mode of {} (period {:.4g}, damping ratio {:.3g}{}, stable below dt = {:.4g})",
                          mode_name(o.mode), o.where, period, o.zeta,
                          lagged ? fmt::format(", {:.3g} after the spring lag", o.zeta - 0.5 * o.omega0 * dt) : "",
                          dt_stable);
      way_out = remedies(who, o, dt, spring_first);
    }
    shortest_period = std::min(shortest_period, period);
    if (o.zeta > 1.0 && overdamped.empty())
      overdamped = fmt::format("{} mode of {} is overdamped (damping ratio {:.3g})", mode_name(o.mode),
                               o.where, o.zeta);
    if (lagged && lag_note.empty() && o.zeta > 0.0)
      lag_note = fmt::format("{}: the spring update leaves the {} mode of {} {:.0f}% of its viscosity at "
                             "this timestep\n", who.name, mode_name(o.mode), o.where,
                             100.0 * std::max(0.0, 1.0 - 0.5 * o.omega0 * dt / o.zeta));
  }
  if (worst.empty()) return;
  // only a run that integrates is stopped (run 0 and minimize merely evaluate)
  const bool integrates = (lmp->update->whichflag == 1) && (lmp->update->nsteps > 0);
  if (worst_ratio >= 1.0 && integrates && guard_stops)
    lmp->error->all(FLERR, "{}: timestep {} makes the integration unstable: {}; remedies: {}", who.name, dt,
                    worst, way_out);

  std::string message;
  if (worst_ratio >= 1.0)
    message = fmt::format("{}: timestep {} would make the integration unstable: {}", who.name, dt, worst);
  else if (dt > PERIOD_FRACTION_WARN * shortest_period || worst_ratio > STABLE_FRACTION_WARN)
    message = fmt::format("{}: timestep {} is large: {}; use dt below {:.4g} (1/20 of the period)", who.name,
                          dt, worst, PERIOD_FRACTION_WARN * shortest_period);
  if (!overdamped.empty()) message += (message.empty() ? who.name + ": " : "; ") + overdamped;
  // say each finding once, not at every re-check
  if (message + lag_note != last_message && lmp->comm->me == 0) {
    if (!message.empty()) lmp->error->warning(FLERR, message);
    if (!lag_note.empty()) utils::logmesg(lmp, lag_note);
  }
  last_message = message + lag_note;
}
