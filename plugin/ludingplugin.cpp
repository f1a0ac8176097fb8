/* ----------------------------------------------------------------------
   ludingplugin.so: registers the project's styles with LAMMPS
   (plugin load, or any *plugin.so in LAMMPS_PLUGIN_PATH)
------------------------------------------------------------------------- */

#include "lammpsplugin.h"
#include "version.h"

#include "fix_dt_contact.h"
#include "fix_grow.h"
#include "fix_wall_luding.h"
#include "pair_luding.h"
#ifdef LUDING_OPENMP
#include "pair_luding_omp.h"
#endif
#ifdef LUDING_KOKKOS
#include "fix_grow_kokkos.h"
#include "fix_neigh_history_luding_kokkos.h"
#include "fix_wall_luding_kokkos.h"
#include "pair_luding_kokkos.h"
#endif

using namespace LAMMPS_NS;

namespace {
template <class Style> void *pair_creator(void *lmp)
{
  return new Style(static_cast<LAMMPS *>(lmp));
}
template <class Style> void *fix_creator(void *lmp, int argc, char **argv)
{
  return new Style(static_cast<LAMMPS *>(lmp), argc, argv);
}

// registers styles under names that LAMMPS keeps (string literals: it stores the pointers)
struct Registry {
  lammpsplugin_regfunc add;
  void *lmp;
  lammpsplugin_t plugin;

  void pair(const char *name, const char *info, lammpsplugin_factory1 *creator)
  {
    plugin.style = "pair";
    plugin.name = name;
    plugin.info = info;
    plugin.creator.v1 = creator;
    add(&plugin, lmp);
  }
  void fix(const char *name, const char *info, lammpsplugin_factory2 *creator)
  {
    plugin.style = "fix";
    plugin.name = name;
    plugin.info = info;
    plugin.creator.v2 = creator;
    add(&plugin, lmp);
  }
};
}    // namespace

extern "C" __attribute__((visibility("default"))) void lammpsplugin_init(void *lmp, void *handle,
                                                                       void *regfunc)
{
  Registry r{(lammpsplugin_regfunc) regfunc, lmp, {}};
  r.plugin.version = LAMMPS_VERSION;
  r.plugin.author = "luding-lammps developers";
  r.plugin.handle = handle;

  r.pair("luding", "Luding elasto-plastic adhesive contact with sliding, rolling, torsion", &pair_creator<PairLuding>);
#ifdef LUDING_OPENMP
  r.pair("luding/omp", "Luding contact model, OpenMP threaded", &pair_creator<PairLudingOMP>);
#endif
#ifdef LUDING_KOKKOS
  // as LAMMPS' own kk styles: NAME/kk and NAME/kk/device on the device, NAME/kk/host on the host
  const char *pair_kk = "Luding contact model, KOKKOS";
  r.pair("luding/kk", pair_kk, &pair_creator<PairLudingKokkos<LMPDeviceType>>);
  r.pair("luding/kk/device", pair_kk, &pair_creator<PairLudingKokkos<LMPDeviceType>>);
  r.pair("luding/kk/host", pair_kk, &pair_creator<PairLudingKokkos<LMPHostType>>);
#endif
  r.fix("grow", "Exponential growth of particle radii at fixed density", &fix_creator<FixGrow>);
  r.fix("wall/luding", "Luding contact law between particles and planes, a cylinder or a region",
        &fix_creator<FixWallLuding>);
  r.fix("dt/contact", "Time step following the contact duration of pair luding", &fix_creator<FixDtContact>);
#ifdef LUDING_KOKKOS
  const char *grow_kk = "Exponential growth of particle radii at fixed density, KOKKOS";
  r.fix("grow/kk", grow_kk, &fix_creator<FixGrowKokkos<LMPDeviceType>>);
  r.fix("grow/kk/device", grow_kk, &fix_creator<FixGrowKokkos<LMPDeviceType>>);
  r.fix("grow/kk/host", grow_kk, &fix_creator<FixGrowKokkos<LMPHostType>>);
  const char *wall_kk = "Luding contact law between particles and walls, KOKKOS (regions on the host)";
  r.fix("wall/luding/kk", wall_kk, &fix_creator<FixWallLudingKokkos<LMPDeviceType>>);
  r.fix("wall/luding/kk/device", wall_kk, &fix_creator<FixWallLudingKokkos<LMPDeviceType>>);
  r.fix("wall/luding/kk/host", wall_kk, &fix_creator<FixWallLudingKokkos<LMPHostType>>);
  const char *history_kk = "Contact histories of pair luding/kk (made by the pair style)";
  r.fix("NEIGH_HISTORY/LUDING/KK/DEVICE", history_kk, &fix_creator<FixNeighHistoryLudingKokkos<LMPDeviceType>>);
  r.fix("NEIGH_HISTORY/LUDING/KK/HOST", history_kk, &fix_creator<FixNeighHistoryLudingKokkos<LMPHostType>>);
#endif
}
