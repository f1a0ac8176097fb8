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
Pair *luding_creator(LAMMPS *lmp)
{
  return new PairLuding(lmp);
}
#ifdef LUDING_OPENMP
Pair *luding_omp_creator(LAMMPS *lmp)
{
  return new PairLudingOMP(lmp);
}
#endif
#ifdef LUDING_KOKKOS
template <class DeviceType> Pair *luding_kokkos_creator(LAMMPS *lmp)
{
  return new PairLudingKokkos<DeviceType>(lmp);
}
template <class DeviceType> Fix *grow_kokkos_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixGrowKokkos<DeviceType>(lmp, argc, argv);
}
template <class DeviceType> Fix *wall_luding_kokkos_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixWallLudingKokkos<DeviceType>(lmp, argc, argv);
}
template <class DeviceType> Fix *history_kokkos_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixNeighHistoryLudingKokkos<DeviceType>(lmp, argc, argv);
}
#endif
Fix *grow_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixGrow(lmp, argc, argv);
}
Fix *wall_luding_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixWallLuding(lmp, argc, argv);
}
Fix *dt_contact_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new FixDtContact(lmp, argc, argv);
}
}    // namespace

extern "C" __attribute__((visibility("default"))) void lammpsplugin_init(void *lmp, void *handle,
                                                                       void *regfunc)
{
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "luding-lammps developers";
  plugin.handle = handle;

  plugin.style = "pair";
  plugin.name = "luding";
  plugin.info = "Luding elasto-plastic adhesive contact with sliding, rolling, torsion";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &luding_creator;
  (*register_plugin)(&plugin, lmp);

#ifdef LUDING_OPENMP
  plugin.name = "luding/omp";
  plugin.info = "Luding contact model, OpenMP threaded";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &luding_omp_creator;
  (*register_plugin)(&plugin, lmp);
#endif

#ifdef LUDING_KOKKOS
  // as LAMMPS' own kk styles: luding/kk and luding/kk/device on the device, luding/kk/host on the host
  plugin.name = "luding/kk";
  plugin.info = "Luding contact model, KOKKOS";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &luding_kokkos_creator<LMPDeviceType>;
  (*register_plugin)(&plugin, lmp);
  plugin.name = "luding/kk/device";
  (*register_plugin)(&plugin, lmp);
  plugin.name = "luding/kk/host";
  plugin.creator.v1 = (lammpsplugin_factory1 *) &luding_kokkos_creator<LMPHostType>;
  (*register_plugin)(&plugin, lmp);
#endif

  plugin.style = "fix";
  plugin.name = "grow";
  plugin.info = "Exponential growth of particle radii at fixed density";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &grow_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "wall/luding";
  plugin.info = "Luding contact law between particles and planes, a cylinder or a region";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &wall_luding_creator;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "dt/contact";
  plugin.info = "Time step following the contact duration of pair luding";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &dt_contact_creator;
  (*register_plugin)(&plugin, lmp);

#ifdef LUDING_KOKKOS
  plugin.name = "grow/kk";
  plugin.info = "Exponential growth of particle radii at fixed density, KOKKOS";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &grow_kokkos_creator<LMPDeviceType>;
  (*register_plugin)(&plugin, lmp);
  plugin.name = "grow/kk/device";
  (*register_plugin)(&plugin, lmp);
  plugin.name = "grow/kk/host";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &grow_kokkos_creator<LMPHostType>;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "wall/luding/kk";
  plugin.info = "Luding contact law between particles and walls, KOKKOS (regions on the host)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &wall_luding_kokkos_creator<LMPDeviceType>;
  (*register_plugin)(&plugin, lmp);
  plugin.name = "wall/luding/kk/device";
  (*register_plugin)(&plugin, lmp);
  plugin.name = "wall/luding/kk/host";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &wall_luding_kokkos_creator<LMPHostType>;
  (*register_plugin)(&plugin, lmp);

  plugin.name = "NEIGH_HISTORY/LUDING/KK/DEVICE";
  plugin.info = "Contact histories of pair luding/kk (made by the pair style)";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &history_kokkos_creator<LMPDeviceType>;
  (*register_plugin)(&plugin, lmp);
  plugin.name = "NEIGH_HISTORY/LUDING/KK/HOST";
  plugin.creator.v2 = (lammpsplugin_factory2 *) &history_kokkos_creator<LMPHostType>;
  (*register_plugin)(&plugin, lmp);
#endif
}
