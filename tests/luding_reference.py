"""An independent implementation of the contact law of docs/pair_luding.rst.

Written from docs/pair_luding.rst, not from the plugin, in plain Python and numpy:
the tests drive two spheres through prescribed motions in LAMMPS and replay
the recorded states through this model, step by step.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Mode:
    k: float
    gamma: float
    mu_s: float
    mu_d: float


@dataclass
class Model:
    k1: float
    k2: float
    kc: float
    phi_f: float
    gamma_n: float
    slide: Mode | None = None
    roll: Mode | None = None
    twist: Mode | None = None
    # the friction springs take this step's increment before the force
    # (pair_style luding spring_update before) instead of after it (Luding 2008, the default)
    spring_first: bool = False
    # the Coulomb limit takes the net normal force max(0, f_n) (pair_style luding
    # coulomb net) instead of max(0, f_n + kc delta) (Luding 2008, the default)
    coulomb_net: bool = False
    # constant pull-off force while in contact (pair_coeff ... pulloff f0; Table 2: none)
    f0: float = 0.0

    def pair_style(self) -> str:
        return ("pair_style luding" + (" spring_update before" if self.spring_first else "")
                + (" coulomb net" if self.coulomb_net else ""))

    def pair_coeff(self, types: str = "* *") -> str:
        words = ["normal", self.k1, self.k2, self.kc, self.phi_f, self.gamma_n]
        if self.f0:
            words += ["pulloff", self.f0]
        for name, mode in (("tangential", self.slide), ("rolling", self.roll), ("twisting", self.twist)):
            if mode is not None:
                words += [name, mode.k, mode.gamma, mode.mu_s, mode.mu_d]
        return f"pair_coeff {types} " + " ".join(str(w) for w in words)


@dataclass
class Contact:
    """History of one contact, as docs/pair_luding.rst defines it."""
    delta_max: float = 0.0
    xi_t: np.ndarray = field(default_factory=lambda: np.zeros(3))
    xi_r: np.ndarray = field(default_factory=lambda: np.zeros(3))
    xi_o: np.ndarray = field(default_factory=lambda: np.zeros(3))


@dataclass
class Result:
    force_i: np.ndarray
    torque_i: np.ndarray
    torque_j: np.ndarray
    f_hys: float
    f_n: float
    sliding: dict
    energy: float


def normal_force(m: Model, delta: float, a12: float, c: Contact) -> tuple[float, float]:
    """f_hys and k2 after updating c.delta_max."""
    if m.k2 > m.k1:
        dstar = m.k2 / (m.k2 - m.k1) * m.phi_f * 2 * a12
    else:
        dstar = np.inf
    if delta > c.delta_max:
        c.delta_max = min(delta, dstar)
    if c.delta_max < dstar:
        k2 = m.k1 + (m.k2 - m.k1) * c.delta_max / dstar
    else:
        k2 = m.k2
    delta0 = (1 - m.k1 / k2) * c.delta_max
    f = k2 * (delta - delta0)
    if f < -m.kc * delta:
        f = -m.kc * delta
        c.delta_max = (k2 + m.kc) / (k2 - m.k1) * delta
    return f, k2


def _in_plane(xi: np.ndarray, n: np.ndarray) -> np.ndarray:
    length = np.linalg.norm(xi)
    if length == 0:
        return xi
    projected = xi - np.dot(xi, n) * n
    plen = np.linalg.norm(projected)
    return projected * (length / plen) if plen > 0 else np.zeros(3)


def _stick_slip(mode: Mode, f_coulomb: float, v: np.ndarray, xi: np.ndarray, dt: float,
                spring_first: bool):
    if spring_first:
        xi = xi + v * dt
    f0 = -mode.k * xi - mode.gamma * v
    if np.linalg.norm(f0) <= mode.mu_s * f_coulomb:
        return f0, (xi if spring_first else xi + v * dt), False
    f = mode.mu_d * f_coulomb * f0 / np.linalg.norm(f0)
    return f, -(f + mode.gamma * v) / mode.k, True


def contact(m: Model, c: Contact, xi_pos, xj_pos, vi, vj, wi, wj, ai, aj, dt) -> Result:
    """Force and torques on i (and torque on j) of the contact i-j; advances c."""
    d = np.asarray(xi_pos) - np.asarray(xj_pos)
    r = np.linalg.norm(d)
    n = d / r
    delta = ai + aj - r
    a12 = ai * aj / (ai + aj)
    f_hys, k2 = normal_force(m, delta, a12, c)
    energy = f_hys**2 / (2 * k2)
    v_n = -np.dot(np.asarray(vi) - np.asarray(vj), n)
    # the pull-off force attracts; like adhesion it does not reduce friction in the default reading
    f_n = f_hys + m.gamma_n * v_n - m.f0
    force = f_n * n
    torque_i = np.zeros(3)
    torque_j = np.zeros(3)
    f_coulomb = max(0.0, f_n if m.coulomb_net else f_n + m.kc * delta + m.f0)
    api, apj = ai - delta / 2, aj - delta / 2
    apij = 2 * api * apj / (api + apj)
    wi, wj = np.asarray(wi), np.asarray(wj)
    sliding = {}
    if m.slide is not None:
        dv = np.asarray(vi) - np.asarray(vj)
        v_t = dv - np.dot(dv, n) * n + api * np.cross(n, wi) + apj * np.cross(n, wj)
        c.xi_t = _in_plane(c.xi_t, n)
        f_t, c.xi_t, sliding["slide"] = _stick_slip(m.slide, f_coulomb, v_t, c.xi_t, dt, m.spring_first)
        force = force + f_t
        torque_i -= api * np.cross(n, f_t)
        torque_j -= apj * np.cross(n, f_t)
        energy += 0.5 * m.slide.k * np.dot(c.xi_t, c.xi_t)
    if m.roll is not None:
        v_r = -apij * (np.cross(n, wi) - np.cross(n, wj))
        c.xi_r = _in_plane(c.xi_r, n)
        f_r, c.xi_r, sliding["roll"] = _stick_slip(m.roll, f_coulomb, v_r, c.xi_r, dt, m.spring_first)
        torque_i += apij * np.cross(n, f_r)
        torque_j -= apij * np.cross(n, f_r)
        energy += 0.5 * m.roll.k * np.dot(c.xi_r, c.xi_r)
    if m.twist is not None:
        v_o = apij * np.dot(n, wi - wj) * n
        # the torsion spring lies along n: turn it with n, keeping its length
        c.xi_o = np.copysign(np.linalg.norm(c.xi_o), np.dot(c.xi_o, n)) * n
        f_o, c.xi_o, sliding["twist"] = _stick_slip(m.twist, f_coulomb, v_o, c.xi_o, dt, m.spring_first)
        torque_i += apij * f_o
        torque_j -= apij * f_o
        energy += 0.5 * m.twist.k * np.dot(c.xi_o, c.xi_o)
    return Result(force, torque_i, torque_j, f_hys, f_n, sliding, energy)


def mixed(a: Model, b: Model) -> Model:
    """Coefficients of an unlike pair given only its like pairs: the geometric mean of each."""
    g = lambda x, y: float(np.sqrt(x * y))  # noqa: E731
    mode = lambda x, y: None if x is None else Mode(g(x.k, y.k), g(x.gamma, y.gamma), g(x.mu_s, y.mu_s),  # noqa: E731
                                                     g(x.mu_d, y.mu_d))
    return Model(g(a.k1, b.k1), g(a.k2, b.k2), g(a.kc, b.kc), g(a.phi_f, b.phi_f), g(a.gamma_n, b.gamma_n),
                 mode(a.slide, b.slide), mode(a.roll, b.roll), mode(a.twist, b.twist), a.spring_first,
                 a.coulomb_net, g(a.f0, b.f0))


def restitution_and_duration(k: float, gamma: float, m12: float) -> tuple[float, float]:
    """Eqs. (3) and (4) of the paper: coefficient of restitution and contact duration."""
    eta = gamma / (2 * m12)
    omega = np.sqrt(k / m12 - eta**2)
    t_c = np.pi / omega
    return float(np.exp(-eta * t_c)), float(t_c)


def wall_contact(m: Model, c: Contact, d, vi, v_wall, wi, ai, dt) -> Result:
    """Force and torque on sphere i of its contact with a wall: a sphere j of infinite
    radius and mass that does not spin (docs/fix_wall_luding.rst).  d is the vector from
    the wall's nearest point to the centre of i.  The limits a_j -> infinity of the
    sphere-sphere law: a12 = a_i, a'_ij = 2 a'_i, and no sliding arm of the wall."""
    d = np.asarray(d, dtype=float)
    r = np.linalg.norm(d)
    n = d / r
    delta = ai - r
    f_hys, k2 = normal_force(m, delta, ai, c)
    energy = f_hys**2 / (2 * k2)
    dv = np.asarray(vi) - np.asarray(v_wall)
    f_n = f_hys - m.gamma_n * np.dot(dv, n) - m.f0
    force = f_n * n
    torque = np.zeros(3)
    f_coulomb = max(0.0, f_n if m.coulomb_net else f_n + m.kc * delta + m.f0)
    api = ai - delta / 2
    apij = 2 * api
    wi = np.asarray(wi)
    sliding = {}
    if m.slide is not None:
        v_t = dv - np.dot(dv, n) * n + api * np.cross(n, wi)
        c.xi_t = _in_plane(c.xi_t, n)
        f_t, c.xi_t, sliding["slide"] = _stick_slip(m.slide, f_coulomb, v_t, c.xi_t, dt, m.spring_first)
        force = force + f_t
        torque -= api * np.cross(n, f_t)
    if m.roll is not None:
        c.xi_r = _in_plane(c.xi_r, n)
        f_r, c.xi_r, sliding["roll"] = _stick_slip(m.roll, f_coulomb, -apij * np.cross(n, wi), c.xi_r, dt,
                                                   m.spring_first)
        torque += apij * np.cross(n, f_r)
    if m.twist is not None:
        c.xi_o = np.copysign(np.linalg.norm(c.xi_o), np.dot(c.xi_o, n)) * n
        f_o, c.xi_o, sliding["twist"] = _stick_slip(m.twist, f_coulomb, apij * np.dot(n, wi) * n, c.xi_o, dt,
                                                    m.spring_first)
        torque += apij * f_o
    return Result(force, torque, np.zeros(3), f_hys, f_n, sliding, energy)
