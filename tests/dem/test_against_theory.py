"""The DEM against answers that do not come from its own probes.

- Energy balance of Lees-Edwards shear, exact for any window: the fluctuation energy (peculiar kinetic +
  elastic) changes by the shear work gammadot V int(tau dt) minus the dashpot dissipation
  int(sum gamma_n m_eff v_n^2 dt); with e = 1 there is no dissipation and shear heats the gas. The
  stress, the energies and the dissipation are recomputed here by brute force over all pairs from the
  contact law (dem.contact's gamma_n), not taken from dem.probes.
- The linear mean velocity profile that Lees-Edwards boundaries alone impose on a gas started at rest,
  and the stress tensor's symmetry: sigma_xz = sigma_yz = 0 on average (the z -> -z mirror symmetry of
  simple shear). sigma_xy = sigma_yx holds pair by pair for these central forces, so it is not asserted
  (it could not fail); the frictional stress is checked against LAMMPS's in steady shear
  (tests/dem/test_lammps_engine.py).
- The contact-time probe in a dilute gas against the binary contact time t_DEM.
- LAMMPS (gran/hooke, the same start) for dense T*, where no theory is exact (skipped, saying so,
  without `lmp`).
"""

from __future__ import annotations

import math
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

import dem
from dem.contact import damping_coefficient
from dem.probes import snapshot
from dem.scenes import Cooling, SimpleShear, build


@pytest.fixture(autouse=True)
def one_thread():
    """System.run uses numba's current thread count (dem.run sets it from `threads`; here we call System)."""
    import numba

    before = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(before)


def brute_force(s) -> dict:
    """Stress tensor (all 9 components, compressive positive), energies and dashpot power of a System, O(N^2).

    Nearest Lees-Edwards images from the geometry's offset at time t; positions may be unwrapped."""
    g = s.geo
    pos, vel, rad, m = s.pos, s.vel, s.radius, s.mass
    i, j = np.triu_indices(s.n, 1)
    d = pos[j] - pos[i]
    dv = vel[j] - vel[i]
    sy = -np.floor(d[:, 1] / g.Ly + 0.5)
    d[:, 1] += sy * g.Ly
    d[:, 0] += sy * g.le_shift(s.t)
    dv[:, 0] += sy * g.shear_velocity
    d[:, 0] -= np.floor(d[:, 0] / g.Lx + 0.5) * g.Lx
    d[:, 2] -= np.floor(d[:, 2] / g.Lz + 0.5) * g.Lz
    r = np.linalg.norm(d, axis=1)
    touch = r < rad[i] + rad[j]
    d, dv, r, i, j = d[touch], dv[touch], r[touch], i[touch], j[touch]
    n = d / r[:, None]
    delta = rad[i] + rad[j] - r
    v_app = -np.einsum("ij,ij->i", dv, n)
    meff = m[i] * m[j] / (m[i] + m[j])
    gamma = damping_coefficient(s.k_n, s.e, meff) if s.e < 1.0 else np.zeros_like(meff)
    fn = s.k_n * delta + gamma * meff * v_app  # repulsive, along -n on i
    c = vel.copy()
    c[:, 0] -= g.gammadot * (pos[:, 1] - g.yc)  # peculiar velocity
    kinetic = np.einsum("i,ij,ik->jk", m, c, c)
    virial = np.einsum("i,ij,ik->jk", fn, -d, -n)  # sum r_ij (x) f_ij, r_ij = r_i - r_j
    return {
        "stress": (kinetic + virial) / g.volume,
        "E": 0.5 * float(np.sum(m[:, None] * c * c)) + 0.5 * s.k_n * float(np.sum(delta**2)),
        "D": float(np.sum(gamma * meff * v_app**2)),
        "T": float(np.sum(m[:, None] * c * c) / (3.0 * m.sum())),
    }


def _balance(e: float, steps: int, every: int) -> dict:
    p = SimpleShear(d=1.0, rho=1.0, phi=0.5, e=e, particles=200, kstar=1e4, T0=1.0, strain=1.0)
    s = build(p).system
    s.run(200)  # off the lattice start
    rows = [brute_force(s)]
    t = [s.t]
    for _ in range(steps // every):
        s.run(every)
        rows.append(brute_force(s))
        t.append(s.t)
    t = np.asarray(t)
    tau = np.array([-r["stress"][0, 1] for r in rows])
    D = np.array([r["D"] for r in rows])
    work = p.gammadot * s.geo.volume * float(np.trapezoid(tau, t))
    dissipated = float(np.trapezoid(D, t))
    return {
        "dE": rows[-1]["E"] - rows[0]["E"],
        "work": work,
        "dissipated": dissipated,
        "T0": rows[0]["T"],
        "T1": rows[-1]["T"],
        "last": rows[-1],
        "s": s,
    }


def test_elastic_shear_heats_by_exactly_the_shear_work():
    """e = 1: no dissipation, so the fluctuation energy grows by gammadot V int(tau dt) (and T rises)."""
    b = _balance(1.0, steps=2000, every=2)
    assert b["dissipated"] == 0.0
    assert b["T1"] > 1.2 * b["T0"]
    assert b["dE"] == pytest.approx(b["work"], rel=1.5e-4), b  # measured 6.4e-5 (sampling every 2 steps)


def test_inelastic_shear_energy_balance():
    """e = 0.9: change of fluctuation energy = shear work - dashpot dissipation over the window."""
    b = _balance(0.9, steps=2000, every=2)
    assert b["dissipated"] > 0.3 * b["work"]
    # measured 1.2e-3 W: Verlet's dashpot sees half-step velocities, the sum here full-step ones (O(dt))
    assert b["dE"] == pytest.approx(b["work"] - b["dissipated"], abs=2.5e-3 * b["work"]), b


def test_brute_force_stress_equals_the_probe():
    """The probe's virial (neighbour list, image codes) and the all-pairs one agree to round-off."""
    s = build(SimpleShear(d=1.0, rho=1.0, phi=0.5, e=0.9, particles=200, kstar=1e4, strain=1.0)).system
    s.run(1500)
    ref = brute_force(s)["stress"]
    got = snapshot(s).stress
    assert np.allclose(got, ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())


def _wrapped(s) -> tuple[np.ndarray, np.ndarray]:
    """y in [0, Ly) and u_x of the same particles seen in the primary cell (Lees-Edwards velocity shift)."""
    g = s.geo
    k = np.floor(s.pos[:, 1] / g.Ly)
    return s.pos[:, 1] - k * g.Ly, s.vel[:, 0] - k * g.shear_velocity


def test_lees_edwards_boundaries_alone_impose_the_linear_profile():
    """A dense gas started with no mean flow: only the moving images can shear it; the mean u_x(y) becomes
    gammadot (y - Ly/2) with the imposed slope, and sigma_xz, sigma_yz vanish on average (z -> -z mirror)."""
    p = SimpleShear(d=1.0, rho=1.0, phi=0.5, e=0.9, particles=200, kstar=1e4, T0=1.0, strain=1.0)
    s = build(p).system
    g = s.geo
    s.vel[:, 0] -= p.gammadot * (s.pos[:, 1] - g.yc)  # remove the profile the scene starts on
    s.vel -= s.vel.mean(axis=0)
    dt = s.dt
    nslab = 6
    s.run(int(round(STRAIN_SETTLE / p.gammadot / dt)))
    sums, counts, stresses = np.zeros(nslab), np.zeros(nslab), []
    for _ in range(SAMPLES):
        s.run(int(round(STRAIN_SAMPLE / p.gammadot / dt)))
        y, ux = _wrapped(s)
        k = np.minimum((y / g.Ly * nslab).astype(int), nslab - 1)
        sums += np.bincount(k, weights=ux, minlength=nslab)
        counts += np.bincount(k, minlength=nslab)
        stresses.append(brute_force(s)["stress"])
    yc = (np.arange(nslab) + 0.5) * g.Ly / nslab
    u = sums / counts
    slope, icpt = np.polyfit(yc - g.yc, u, 1)
    resid = u - (slope * (yc - g.yc) + icpt)
    st = np.array(stresses)
    tau = -st[:, 0, 1].mean()
    err = lambda a: a.std(ddof=1) / math.sqrt(a.size)  # noqa: E731  (samples 0.5 strain apart: ~independent)
    print(
        f"slope/gammadot = {slope / p.gammadot:.4f}, intercept = {icpt:.3g}, max residual/(gammadot Ly) = "
        f"{np.abs(resid).max() / (p.gammadot * g.Ly):.3g}; tau = {tau:.4g}, sigma_xz = {st[:, 0, 2].mean():.3g} "
        f"+- {err(st[:, 0, 2]):.2g}, sigma_yz = {st[:, 1, 2].mean():.3g} +- {err(st[:, 1, 2]):.2g}"
    )
    assert slope == pytest.approx(p.gammadot, rel=SLOPE_TOL)
    assert np.abs(resid).max() < RESID_TOL * p.gammadot * g.Ly
    assert abs(icpt) < RESID_TOL * p.gammadot * g.Ly
    for a, b in ((0, 2), (1, 2)):
        assert abs(st[:, a, b].mean()) < 4 * err(st[:, a, b]) and abs(st[:, a, b].mean()) < 0.1 * tau


# measured: slope 0.981 gammadot, largest slab residual 0.0038 gammadot Ly, intercept 6e-4 gammadot Ly
STRAIN_SETTLE, STRAIN_SAMPLE, SAMPLES = 10.0, 0.5, 40
SLOPE_TOL, RESID_TOL = 0.04, 0.008


def binary_contact_times(
    k_n: float, m_eff: float, d: float, T: float, n: int = 4000, steps_per_tc: int = 1000, seed: int = 0
) -> np.ndarray:
    """Durations of elastic LSD collisions drawn as an equilibrium gas collides, from the two-body problem.

    Collisions come with relative speed g weighted g^3 exp(-g^2/(4T)) (flux times the Maxwellian of the
    relative velocity) and b^2 uniform on [0, d^2]; each relative orbit r'' = (k_n/m_eff)(d - |r|) r/|r|
    is integrated (velocity Verlet, t_DEM/steps_per_tc, the exit interpolated inside the step) from contact
    to separation. Head-on, it is t_DEM; oblique contacts end sooner (the orbit swings round)."""
    rng = np.random.default_rng(seed)
    g = np.sqrt(4.0 * T * rng.gamma(2.0, 1.0, n))
    sin = np.sqrt(rng.random(n))
    r = np.zeros((n, 2))
    r[:, 0] = d
    v = np.stack([-g * np.sqrt(1.0 - sin * sin), g * sin], axis=1)
    w2 = k_n / m_eff
    h = math.pi / math.sqrt(w2) / steps_per_tc

    def acc(x: np.ndarray) -> np.ndarray:
        rr = np.linalg.norm(x, axis=1)
        return (w2 * (d - rr) / rr)[:, None] * x

    a, t, live, r_prev = acc(r), 0.0, np.ones(n, bool), np.full(n, d)
    t_end = np.full(n, np.nan)
    while live.any() and t < 3.0 * math.pi / math.sqrt(w2):
        v += 0.5 * h * a
        r += h * v
        a = acc(r)
        v += 0.5 * h * a
        t += h
        rr = np.linalg.norm(r, axis=1)
        out = live & (rr >= d)
        t_end[out] = t - h + h * (d - r_prev[out]) / (rr[out] - r_prev[out])
        live &= ~out
        r_prev = rr
    assert not live.any()
    return t_end


def test_contact_time_probe_against_binary_collisions_in_a_dilute_gas():
    """Elastic gas at phi = 0.05 (T stays T0): the probe's mean contact time t'_DEM equals the two-body
    average over the gas's collisions, 5.6 % below the head-on t_DEM at t_DEM = 0.03 t_E0.

    Measured: DEM 0.9452 t_DEM (554 contacts, dt = t_DEM/200), two-body 0.9436 +- 0.0013 (4000 collisions)."""
    p0 = Cooling(d=1.0, rho=6.0 / math.pi, T0=1.0, phi=0.05, e=1.0, particles=300, tc_tE0=0.03, time_tE=4.0, samples=20)
    b = build(p0)
    r = dem.run(
        Cooling(
            d=1.0,
            rho=6.0 / math.pi,
            T0=1.0,
            phi=0.05,
            e=1.0,
            particles=300,
            tc_tE0=0.03,
            time_tE=4.0,
            samples=20,
            dt=b.t_dem / 200,
        )
    )
    durations = binary_contact_times(b.info["kn"], float(b.system.mass[0]) / 2.0, p0.d, p0.T0) / b.t_dem
    expected = float(durations.mean())
    count = int(r.info["contacts_ended"])
    # the DEM's mean over `count` contacts scatters like the two-body durations do
    sigma = float(durations.std()) * math.sqrt(1.0 / count + 1.0 / durations.size)
    assert count > 300
    assert r.tc_ratio == pytest.approx(expected, abs=3 * sigma), (r.tc_ratio, expected, sigma)
    assert 1.0 - r.tc_ratio > 10 * sigma  # the probe sees the oblique contacts' shortening, not just t_DEM
    assert binary_contact_times(
        b.info["kn"], float(b.system.mass[0]) / 2.0, p0.d, 1e-8 * p0.T0, n=200
    ).mean() == pytest.approx(b.t_dem, rel=1e-3)  # slow collisions: the orbit barely turns, head-on t_DEM


# ------------------------------------------------------------------ LAMMPS, where no theory is exact
def _lammps():
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
    import dem_lammps

    return dem_lammps


LMP = shutil.which("lmp") or shutil.which("lmp_serial")


@pytest.mark.skipif(
    LMP is None,
    reason="LAMMPS not installed (`lmp` not on PATH; Debian: apt-get install lammps): "
    "the dense T* against LAMMPS is NOT checked",
)
def test_dense_shear_temperature_against_lammps(tmp_path):
    """phi = 0.5, e = 0.9: dem's T* and LAMMPS gran/hooke's (its own temp/deform) from the same start, same
    k_n, gamma_n, dt, steps; four independent seeds each, the means within 5 errors of their difference
    from the seeds' spread (one run's block error, the old footing, understates it)."""
    dems, lmps = [], []
    for seed in (1, 2, 3, 4):
        p = SimpleShear(d=1.0, rho=1.0, phi=0.5, e=0.9, kstar=1e4, particles=250, strain=20.0, samples=200, seed=seed)
        r = dem.run(p)
        s = build(p).system
        steps = r.particle_steps // s.n
        lr = _lammps().run_lammps(
            s,
            rho=p.rho,
            e=p.e,
            gammadot=p.gammadot,
            steps=steps,
            avg_from=steps // 2,
            skin=p.skin * p.d,
            workdir=str(tmp_path),
        )
        dems.append(r.T_star)
        lmps.append(lr["T_star"])
    a, b = np.array(dems), np.array(lmps)
    sigma = math.sqrt(a.var(ddof=1) / a.size + b.var(ddof=1) / b.size)
    print(f"T*: dem {a.mean():.4f}, LAMMPS {b.mean():.4f} +- {sigma:.4f} (4 seeds each)")
    assert abs(a.mean() - b.mean()) < 5.0 * sigma and 0.0 < sigma < 0.05 * a.mean()
