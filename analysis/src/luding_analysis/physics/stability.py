"""Where explicit integration of each contact mode goes unstable: the exact limit of the linear
step map (what pair_style luding's time-step guard uses, written here independently) and a
probe that measures it on two spheres in LAMMPS (needs LAMMPS' Python module and the plugin on
LAMMPS_PLUGIN_PATH).  Used by tests/test_stability.py and bench/stability_map.py.

Velocity Verlet (forces from half-step velocities) is stable for
omega0 dt < 2 (sqrt(1 + zeta^2) - zeta).  The friction springs take their force
from the spring before this step's increment (step 3 of the friction rule in
docs/pair_luding.rst), a lag that acts as a viscosity -k dt: their damping ratio
is zeta - omega0 dt / 2 and an undamped spring gains energy at any time step."""

from __future__ import annotations

import math

import numpy as np

A, RHO = 5e-4, 2000.0
MASS = RHO * 4 / 3 * math.pi * A**3
INV_M12 = 2 / MASS
STIFF = 1000.0
PULLOFF = 1e-3  # holds the spheres at an overlap PULLOFF / k2 = 1e-5  # the mode under test is ten times stiffer than the normal spring

# mode -> (pair_coeff blocks, effective inverse mass factor, initial motion of sphere 2)
MODES = {
    "normal": ("", 1.0, "set atom 2 vx -1e-4"),
    "tangential": (f"tangential {STIFF} {{gamma}} 1e6 1e6", 3.5, "set atom 2 vy 1e-4"),
    "rolling": (f"rolling {STIFF} {{gamma}} 1e6 1e6", 2.5, "set atom 2 omega 0 0 0.2"),
    "twisting": (f"twisting {STIFF} {{gamma}} 1e6 1e6", 2.5, "set atom 2 omega 0.2 0 0"),
}


def contact_duration(k: float, gamma: float, m12: float) -> float:
    """Eq. (3) of the paper: t_c = pi/omega, omega = sqrt(k/m12 - eta^2), eta = gamma/(2 m12), for
    a normal contact of stiffness k (k2 unloading) and viscosity gamma between two spheres of
    reduced mass m12 (m/2 for equal ones): what fix dt/contact divides by F."""
    eta = gamma / (2 * m12)
    return math.pi / math.sqrt(k / m12 - eta**2)


def limit(k: float, gamma: float, inv_mass: float, lagged: bool) -> float:
    """Largest stable step: the spectral radius of one step of the linear map
    (x, v, xi, f) -> next, for unit mass, equals 1 there."""
    omega0 = math.sqrt(k * inv_mass)
    g = gamma * inv_mass / omega0  # 2 zeta, in units of omega0 = m = 1

    def radius(h: float) -> float:
        vh = np.array([0, 1, 0, h / 2])
        x1 = np.array([1, 0, 0, 0]) + h * vh
        xi1 = (x1 if not lagged else np.array([0, 0, 1, 0]) + h * vh)
        f1 = -(xi1 if not lagged else np.array([0, 0, 1, 0])) - g * vh
        v1 = vh + h / 2 * f1
        return max(abs(np.linalg.eigvals(np.array([x1, v1, xi1, f1]))))

    lo, hi = 0.0, 2.0
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if radius(mid) <= 1 + 1e-12 else (lo, mid)
    return lo / omega0


def blows_up(mode: str, gamma: float, dt: float) -> bool:
    """Two spheres held at an overlap of 1e-5 by a pull-off force, the mode under
    test kicked to an amplitude far below it: does the energy grow a hundredfold?"""
    blocks, _, kick = MODES[mode]
    gamma_n = gamma if mode == "normal" else 0.0
    from lammps import lammps

    lmp = lammps(cmdargs=["-log", "none", "-nocite", "-screen", "none"])
    lmp.commands_string(f"""
        units lj
        atom_style sphere
        atom_modify map array
        comm_modify vel yes
        region box block -0.01 0.01 -0.01 0.01 -0.01 0.01
        create_box 1 box
        create_atoms 1 single 0 0 0
        create_atoms 1 single {2 * A - 1e-5} 0 0
        set atom * diameter {2 * A}
        set atom * density {RHO}
        neighbor 2e-4 bin
        pair_style luding guard warn
        pair_coeff * * normal 100 100 0 0.05 {gamma_n} pulloff {PULLOFF} {blocks.format(gamma=gamma)}
        {kick}
        fix nve all nve/sphere
        compute rot all erotate/sphere
        compute tr all ke
        variable delta equal {2 * A}-(x[2]-x[1])
        # energy above the minimum: pe holds the springs, not the pull-off's work
        variable e equal c_tr+c_rot+pe-{PULLOFF}*v_delta+{PULLOFF**2 / (2 * 100.0)}
        thermo_style custom step pe v_e v_delta
        thermo_modify norm no lost ignore
        timestep {dt}
        run 0""")
    excess0 = lmp.extract_variable("e")
    lmp.command("run 400")
    excess, delta = lmp.extract_variable("e"), lmp.extract_variable("delta")
    lost = lmp.get_natoms() < 2  # flung out of the box
    lmp.close()
    return lost or not (math.isfinite(excess) and excess < 100 * excess0 and delta > 0)
