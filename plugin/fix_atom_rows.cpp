/* ----------------------------------------------------------------------
   per-atom rows that travel with their atoms
------------------------------------------------------------------------- */

#include "fix_atom_rows.h"

#include "atom.h"
#include "memory.h"

#include <algorithm>

using namespace LAMMPS_NS;

FixAtomRows::FixAtomRows(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), rows(nullptr), width(0), restart_width(0), registered(false)
{
  create_attribute = 1;
}

FixAtomRows::~FixAtomRows()
{
  if (copymode) return;
  if (registered) {
    atom->delete_callback(id, Atom::GROW);
    if (restart_peratom) atom->delete_callback(id, Atom::RESTART);
  }
  memory->destroy(rows);
}

void FixAtomRows::create_rows()
{
  restart_peratom = restart_width > 0 ? 1 : 0;
  FixAtomRows::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  if (restart_peratom) atom->add_callback(Atom::RESTART);
  registered = true;
  for (int i = 0; i < atom->nlocal; i++) fresh_row(i);
}

double FixAtomRows::memory_usage()
{
  return static_cast<double>(atom->nmax) * width * sizeof(double);
}

void FixAtomRows::grow_arrays(int nmax)
{
  memory->grow(rows, nmax, width, "fix_atom_rows:rows");
}

void FixAtomRows::copy_arrays(int i, int j, int /*delflag*/)
{
  sync_rows();
  std::copy(rows[i], rows[i] + width, rows[j]);
  rows_modified();
}

void FixAtomRows::set_arrays(int i)
{
  sync_rows();
  fresh_row(i);
  rows_modified();
}

int FixAtomRows::pack_exchange(int i, double *buf)
{
  sync_rows();
  std::copy(rows[i], rows[i] + width, buf);
  return width;
}

int FixAtomRows::unpack_exchange(int nlocal, double *buf)
{
  sync_rows();
  std::copy(buf, buf + width, rows[nlocal]);
  rows_modified();
  return width;
}

int FixAtomRows::pack_restart(int i, double *buf)
{
  // buf[0] is the count including itself, as LAMMPS' fixes write it
  sync_rows();
  buf[0] = restart_width + 1;
  std::copy(rows[i], rows[i] + restart_width, buf + 1);
  return restart_width + 1;
}

void FixAtomRows::unpack_restart(int nlocal, int nth)
{
  // skip to the nth fix's values in this atom's restart data
  const double *extra = atom->extra[nlocal];
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[m]);
  sync_rows();
  std::copy(extra + m + 1, extra + m + 1 + restart_width, rows[nlocal]);
  rows_modified();
}
