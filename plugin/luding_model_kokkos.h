/* -*- c++ -*- ----------------------------------------------------------
   A model's kinds on the device (the kk styles): each kind's coefficients
   and mode set, copied from the host's Luding::Model at init.
------------------------------------------------------------------------- */

#ifndef LMP_LUDING_MODEL_KOKKOS_H
#define LMP_LUDING_MODEL_KOKKOS_H

#include "luding_model.h"

#include "kokkos_type.h"

#include <algorithm>
#include <string>

namespace LAMMPS_NS {
namespace Luding {

  template <class DeviceType> struct DeviceModel {
    Kokkos::View<Coeffs *, DeviceType> coeffs;
    Kokkos::View<int *, DeviceType> modes;    // a kind without blocks (never evaluated) as 0

    void copy(const Model &model, const std::string &label)
    {
      const int n = static_cast<int>(model.coeffs.size());
      coeffs = Kokkos::View<Coeffs *, DeviceType>(label + ":coeffs", n);
      modes = Kokkos::View<int *, DeviceType>(label + ":modes", n);
      auto h_coeffs = Kokkos::create_mirror_view(coeffs);
      auto h_modes = Kokkos::create_mirror_view(modes);
      for (int k = 0; k < n; k++) {
        h_coeffs(k) = model.coeffs[k];
        h_modes(k) = std::max(model.modes[k], 0);
      }
      Kokkos::deep_copy(coeffs, h_coeffs);
      Kokkos::deep_copy(modes, h_modes);
    }
  };

}    // namespace Luding
}    // namespace LAMMPS_NS

#endif
