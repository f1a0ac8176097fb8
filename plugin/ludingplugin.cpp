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
}
