"""Independent check of the coupled vehicle-bridge equations.

The equations of motion are assembled here from first principles, not from
``vbicheck.core.coupled``, and integrated another way (scipy's ``solve_ivp``,
DOP853 at rtol 1e-11, piecewise between the instants an axle enters or leaves
the span), then compared with ``vbicheck.core.crossing.analyse_crossing``:

* bridge: simply supported Euler-Bernoulli beam in its sine modes,
  ``q_i'' + 2 zeta w_i q_i' + w_i^2 q_i = (2 / (m L)) sum_j P_j phi_i(x_j)``;
* tyre contact force (compression positive), wheel on the deflected, rough deck:
  ``P_j = kt (y_j - w(x_j, t) - r_j) + ct d/dt (y_j - w(x_j, t) - r_j)`` with the
  total derivative along the moving contact point
  ``d/dt w(x_j(t), t) = sum_i phi_i q_i' + v phi_i'(x_j) q_i`` (the tyre-damper
  term ``v ct phi'`` that a wrong mode-slope sign breaks);
* vehicle: Lagrange's equations of the rigid body (bounce and pitch written as
  the body displacements above the axles) and of the axles, gravity as a load.

Two models: a moving oscillator (one mass on a spring-damper) with a random part
started from rest 40 m before the bridge, and the paper's half car (Table 2) with
same-track axles and the stationary start. For each, the deterministic crossing
and the complex response to one harmonic roughness ``r(x) = exp(i Omega x)``
(what the spectral path integrates per frequency) are compared. The harmonic
response is read through the public seam: a roughness band so narrow (relative
width 1e-7) that ``variance / int G dOmega`` is ``|o(Omega)|^2`` to ~1e-7.

Tolerance 1e-4 of each history's peak (the issue's target). Observed at a 0.5 ms
step: 2e-7 to 3e-5 for the forces, deflections and accelerations, 5e-5 for the
mid-span deflection under the 150 rad/s input (a small peak, mostly the
quasi-static residual); the tolerance is twice the largest. A wrong sign of the
mode slopes (``v ct phi'``) changes the histories by 4e-4 to 8e-2 of their peaks
(every test here fails with it; observed when this test was written).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from vbicheck.case import load_case
from vbicheck.core.crossing import analyse_crossing
from vbicheck.core.settings import resolve

G = 9.81
L, MU, EI, ZETA, N = 40.0, 12000.0, 1.275e11, 0.02, 5  # the paper's bridge, 5 modes
STEP = 5e-4  # [s]: below 0.5 / w_5 so every output sample is an integration node
TOL = 1e-4  # of each history's peak


# --------------------------------------------------------------------------- the model


@dataclasses.dataclass
class Model:
    """Vehicle matrices over its DOFs (suspension only) and its contact data."""

    mass: np.ndarray
    damping: np.ndarray
    stiffness: np.ndarray
    gravity: np.ndarray
    contact: list[int]  # DOF of each tyre
    kt: np.ndarray
    ct: np.ndarray
    offsets: np.ndarray  # behind the front axle [m]
    body: np.ndarray  # centre-of-mass displacement from the DOFs


def moving_oscillator(m: float, k: float, c: float) -> Model:
    """A mass on a spring-damper standing on the deck (one DOF)."""
    return Model(
        mass=np.array([[m]]),
        damping=np.zeros((1, 1)),
        stiffness=np.zeros((1, 1)),
        gravity=np.array([m * G]),
        contact=[0],
        kt=np.array([k]),
        ct=np.array([c]),
        offsets=np.array([0.0]),
        body=np.array([1.0]),
    )


def half_car(mv, iv, s, a1, m1, m2, ks, cs, kt, ct) -> Model:
    """Rigid body (y1 above the front axle, y2 above the rear) on two suspensions.

    Body centre of mass a1*s behind the front axle: y_c = a2 y1 + a1 y2, pitch
    (y2 - y1)/s; T = mv yc'^2 / 2 + iv pitch'^2 / 2 gives the mass matrix below;
    gravity mv g acts at y_c, i.e. (mv g a2, mv g a1) on (y1, y2).
    """
    a2 = 1.0 - a1
    j = iv / s**2
    mass = np.diag([0.0, 0.0, m1, m2])
    mass[:2, :2] = [[mv * a2**2 + j, mv * a1 * a2 - j], [mv * a1 * a2 - j, mv * a1**2 + j]]
    stiff = np.zeros((4, 4))
    damp = np.zeros((4, 4))
    for body_dof, axle_dof in ((0, 2), (1, 3)):
        e = np.zeros(4)
        e[body_dof], e[axle_dof] = 1.0, -1.0
        stiff += ks * np.outer(e, e)
        damp += cs * np.outer(e, e)
    return Model(
        mass=mass,
        damping=damp,
        stiffness=stiff,
        gravity=G * np.array([mv * a2, mv * a1, m1, m2]),
        contact=[2, 3],
        kt=np.array([kt, kt]),
        ct=np.array([ct, ct]),
        offsets=np.array([0.0, s]),
        body=np.array([a2, a1, 0.0, 0.0]),
    )


KI = np.arange(1, N + 1) * np.pi / L
WB = KI**2 * np.sqrt(EI / MU)  # beam circular frequencies [rad/s]
MN = 2.0 / (MU * L)  # inverse modal mass [1/kg]
C_MID = np.sin(KI * L / 2)


def _on(x):
    return (x >= 0.0) & (x <= L)


def phi(x):
    return np.where(_on(x)[:, None], np.sin(np.outer(x, KI)), 0.0)


def dphi(x):
    return np.where(_on(x)[:, None], KI * np.cos(np.outer(x, KI)), 0.0)


def exact_deflection_influence(x):
    """Mid-span deflection per unit force at x (Eq. 24: b (3L^2 - 4b^2) / 48 EI)."""
    b = np.minimum(x, L - x)
    return np.where(_on(x), b * (3 * L**2 - 4 * b**2) / (48 * EI), 0.0)


def residual_flexibility(x):
    """Quasi-static contribution of the modes above N to the mid-span deflection."""
    return exact_deflection_influence(x) - (phi(x) * C_MID * MN / WB**2).sum(axis=1)


class Crossing:
    """The coupled equations of one model at one speed, for one input.

    ``omega_s`` None: deterministic (gravity, smooth deck); else the response to
    ``r(x) = exp(i omega_s x)`` with gravity removed (the random part is linear).
    """

    def __init__(self, model: Model, speed: float, omega_s: float | None):
        self.m, self.v, self.om = model, speed, omega_s
        self.n = model.mass.shape[0]
        self.minv = np.linalg.inv(model.mass)

    def _split(self, z):
        n = self.n
        return z[:N], z[N : 2 * N], z[2 * N : 2 * N + n], z[2 * N + n :]

    def roughness(self, t):
        """Profile under each axle and its time derivative along the path."""
        if self.om is None:
            return 0.0, 0.0
        x = self.v * t - self.m.offsets
        r = np.exp(1j * self.om * x)
        return r, 1j * self.om * self.v * r

    def forces(self, t, z):
        q, qd, y, yd = self._split(z)
        x = self.v * t - self.m.offsets
        ph, dph = phi(x), dphi(x)
        w = ph @ q
        wdot = ph @ qd + self.v * (dph @ q)
        r, rdot = self.roughness(t)
        c = self.m.contact
        return self.m.kt * (y[c] - w - r) + self.m.ct * (yd[c] - wdot - rdot), ph

    def rhs(self, t, z):
        q, qd, y, yd = self._split(z)
        p, ph = self.forces(t, z)
        qdd = -2 * ZETA * WB * qd - WB**2 * q + MN * (ph.T @ p)
        f = -self.m.damping @ yd - self.m.stiffness @ y
        if self.om is None:
            f = f + self.m.gravity
        np.add.at(f, self.m.contact, -p)  # the tyre force pushes its axle up
        return np.concatenate([qd, qdd, yd, self.minv @ f])

    def initial(self, start: str) -> tuple[float, np.ndarray]:
        """(t0, state): the vehicle on the rigid approach road, bridge at rest."""
        n, m = self.n, self.m
        kr = m.stiffness.copy()
        cr = m.damping.copy()
        for j, d in enumerate(m.contact):
            kr[d, d] += m.kt[j]
            cr[d, d] += m.ct[j]
        z = np.zeros(2 * N + 2 * n, dtype=complex if self.om is not None else float)
        if self.om is None:
            z[2 * N : 2 * N + n] = np.linalg.solve(kr, m.gravity)
            return 0.0, z
        if start == "rest":
            return -40.0 / self.v, z  # from rest 40 m before the entrance
        # stationary: the steady harmonic response on the rigid road at t = 0
        w = self.om * self.v
        rhs = np.zeros(n, dtype=complex)
        for j, d in enumerate(m.contact):
            rhs[d] += (m.kt[j] + 1j * w * m.ct[j]) * np.exp(-1j * self.om * m.offsets[j])
        yh = np.linalg.solve(-(w**2) * m.mass + 1j * w * cr + kr, rhs)
        z[2 * N : 2 * N + n] = yh
        z[2 * N + n :] = 1j * w * yh
        return 0.0, z

    def outputs(self, t, z):
        """Mid-span deflection (modal sum + exact quasi-static residual), axle forces,
        body acceleration."""
        q = z[:N]
        p, _ = self.forces(t, z)
        x = self.v * t - self.m.offsets
        defl = C_MID @ q + p @ residual_flexibility(x)
        acc = self.m.body @ self.rhs(t, z)[2 * N + self.n :]
        return np.concatenate([[defl], p, [acc]])

    def solve(self, times: np.ndarray, start: str) -> np.ndarray:
        """Outputs (rows: deflection, axle forces, body acceleration) at ``times``."""
        t0, z = self.initial(start)
        events = np.concatenate([self.m.offsets, self.m.offsets + L]) / self.v
        edges = np.unique(np.concatenate([[t0, times[-1]], events[events > t0]]))
        edges = edges[edges <= times[-1]]
        out = np.empty((2 + len(self.m.offsets), times.size), dtype=z.dtype)
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            sel = np.flatnonzero((times >= a) & (times <= b))
            t_eval = np.unique(np.concatenate([times[sel], [b]]))
            sol = solve_ivp(
                self.rhs, (a, b), z, method="DOP853", rtol=1e-11, atol=1e-14, t_eval=t_eval
            )
            assert sol.success, sol.message
            for i in sel:
                out[:, i] = self.outputs(times[i], sol.y[:, np.searchsorted(sol.t, times[i])])
            z = sol.y[:, -1]
        return out


# ------------------------------------------------------------------ vbicheck's side

BRIDGE_TOML = f"""
[bridge]
span = {L}
mass_per_length = {MU}
flexural_rigidity = {EI}
damping_ratio = {ZETA}
modes = {N}
"""

OSCILLATOR = dict(m=20000.0, k=7.2e6, c=1.0e5)  # f = 3.0 Hz, close to the bridge's 3.2 Hz
OSCILLATOR_TOML = """
[vehicle]
model = "sprung-mass"
mass = 20000.0
stiffness = 7.2e6
damping = 1.0e5
"""
# the paper's Table 2 half car
HALF_CAR = dict(mv=36000.0, iv=144e3, s=2.0, a1=0.5, m1=2000.0, m2=2000.0,
                ks=0.9e7, cs=7.2e4, kt=3.6e7, ct=7.2e4)
HALF_CAR_TOML = """
[vehicle]
model = "half-car"
body_mass = 36000.0
pitch_inertia = 144000.0
axle_spacing = 2.0
cg_position = 0.5
axle_masses = [2000.0, 2000.0]
suspension_stiffness = [9.0e6, 9.0e6]
suspension_damping = [7.2e4, 7.2e4]
tyre_stiffness = [3.6e7, 3.6e7]
tyre_damping = [7.2e4, 7.2e4]
"""


def _case(tmp_path, vehicle_toml: str, band, axle_roughness: str, start: str):
    text = BRIDGE_TOML + vehicle_toml + f"""
[surface]
roughness_coefficients = [1.0e-6]
band = [{band[0]!r}, {band[1]!r}]
[analysis]
speeds = [35.0]
axle_roughness = "{axle_roughness}"
start = "{start}"
approach_length = 40.0
"""
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    return load_case(path)


def vbicheck_crossing(case):
    res = resolve(case.bridge, case.vehicle, case.roughness, np.array([35.0]), case.settings)
    res = dataclasses.replace(res, modes=N, time_step=STEP, frequency_points=8)
    return analyse_crossing(case.bridge, case.vehicle, case.roughness, 35.0, case.settings, res)


def output_rows(n_axles: int) -> list[int]:
    """vbicheck's rows of deflection, axle forces and body acceleration (moment skipped)."""
    return [0, *range(2, 2 + n_axles), 2 + n_axles]


def _relative_error(ours: np.ndarray, theirs: np.ndarray) -> np.ndarray:
    """Largest difference over the crossing, per output, relative to that output's peak."""
    return np.abs(ours - theirs).max(axis=1) / np.abs(theirs).max(axis=1)


CASES = {
    "moving oscillator, rest start": (OSCILLATOR_TOML, moving_oscillator(**OSCILLATOR),
                                      "independent", "rest"),
    "half car, same-track, stationary start": (HALF_CAR_TOML, half_car(**HALF_CAR),
                                               "same-track", "stationary"),
}


@pytest.mark.parametrize("name", list(CASES))
def test_deterministic_crossing_against_an_independent_integration(tmp_path, name):
    toml, model, axles, start = CASES[name]
    cr = vbicheck_crossing(_case(tmp_path, toml, (0.6, 0.6 * (1 + 1e-7)), axles, start))
    ref = Crossing(model, 35.0, None).solve(cr.time, start)
    ours = cr.deterministic[output_rows(len(model.offsets))]
    err = _relative_error(ours, ref)
    assert np.all(err <= TOL), f"{name}: relative errors {err}"


@pytest.mark.parametrize("omega_s", [0.6, 4.3])  # 21 rad/s (body, bridge), 150 rad/s (wheel hop)
@pytest.mark.parametrize("name", list(CASES))
def test_harmonic_roughness_response_against_an_independent_integration(tmp_path, name, omega_s):
    toml, model, axles, start = CASES[name]
    lo, hi = omega_s, omega_s * (1 + 1e-7)
    cr = vbicheck_crossing(_case(tmp_path, toml, (lo, hi), axles, start))
    ref = Crossing(model, 35.0, omega_s).solve(cr.time, start)
    # vbicheck's variance per unit Sd is sum_k G(Omega_k) w_k |o(Omega_k)|^2 over the
    # band, int Omega^-2 dOmega = 1/lo - 1/hi, so its modulus is sqrt(variance / that)
    band_integral = 1.0 / lo - 1.0 / hi
    ours = np.sqrt(np.clip(cr.variance[output_rows(len(model.offsets))], 0, None) / band_integral)
    err = _relative_error(ours, np.abs(ref))
    assert np.all(err <= TOL), f"{name}, Omega = {omega_s}: relative errors {err}"
