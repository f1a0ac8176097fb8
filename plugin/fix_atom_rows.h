/* -*- c++ -*- ----------------------------------------------------------
   A fix whose per-atom state is a row of doubles per atom that travels
   with its atom: grown, copied, exchanged and written to restart files
   here once, for fix grow and fix wall/luding.  Their kk variants keep the
   rows in a DualView (kokkos_atom_rows.h).
------------------------------------------------------------------------- */

#ifndef LMP_FIX_ATOM_ROWS_H
#define LMP_FIX_ATOM_ROWS_H

#include "fix.h"

namespace LAMMPS_NS {

class FixAtomRows : public Fix {
 public:
  FixAtomRows(class LAMMPS *, int, char **);
  ~FixAtomRows() override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override { return restart_width + 1; }
  int maxsize_restart() override { return restart_width + 1; }

 protected:
  double **rows;        // per atom: width values
  int width;            // values per atom
  int restart_width;    // the first restart_width of them go into restart files
  bool registered;      // create_rows() ran: LAMMPS calls the callbacks (a constructor may fail before)

  // a row for every atom there is, each fresh; for a derived constructor, once width is set
  void create_rows();
  virtual void fresh_row(int i) = 0;    // the row of an atom the fix has not seen
  // the kk variants' DualView: its host rows current before the callbacks read them, and
  // marked changed after they write them
  virtual void sync_rows() {}
  virtual void rows_modified() {}
};

}    // namespace LAMMPS_NS

#endif
