#!/usr/bin/env python3
"""An independent lumped-mass tether that replays a cablesim run's ends and payout.

Issue 22's "wrong design": does paying out the sheave's motion raise the vehicle's tension
swing, and why does a replay with the ends prescribed say so where the coupled simulator does
not?

The tether: N point masses joined by N axial spring-dampers (EA/l0, c_a/l0, no push: a slack
segment carries nothing), the cable's wet weight, its added mass across the cable, Morison
drag (normal C_dn, tangential C_f, still water: the simulator's waves move only the tow point),
the coefficients of sim/PARAMETERS.md. The winch pays out by the first segment's unstretched
length. Node 0 follows the recorded sheave (the run's tow_x_m, tow_y_m, tow_z_m, a cubic
Hermite between the 0.1 s rows), node N the recorded vehicle (uuv_x_m ... uuv_z_m), or is the
vehicle, free: 360 kg with the hull's drag and either the simulator's speed and depth loops
(PI with half the measured pull fed forward, back-calculation anti-windup,
sim/PARAMETERS.md "UUV") on the run's recorded speed command, or a constant thrust.

The step (why this one): semi-implicit Euler. The axial spring and damper are implicit, one
tridiagonal solve for the N tensions per step with the directions frozen and an active set for
the slack segments, because at EA 1 MN the damper alone (rate (c_a/EA) omega^2 = 25 700 /s on
9.75 m segments) would hold an explicit step below 0.08 ms. The drag is implicit with frozen
coefficients (a dissipative Picard step, stable at any step; explicit it would need h < 2 /
(168 /s per m/s of normal speed)). Bending (transverse waves, c = sqrt(T/mu) ~ 100 m/s, about
20 rad/s per segment) and the vehicle's loops stay explicit: stable far above the 10 ms used
(10, 5 and 2.5 ms give the same tension statistics within 0.1 %).

The cases: the sea's displacement of the tow point split along the copy's direction u (16.5 deg
below the horizontal toward the vehicle, tests/py/test_sea.py's) and across it; "none", "heave"
(the heave paid out), "along" (-dsp . u paid out), "across" (the sheave's along-u part removed,
no payout) and "along_only" (its across part removed). Each case's change ramps in over 10 s
from the recorded state. How much of the loop the replay keeps: the vehicle prescribed or free,
the payout recorded or the paper's law on the replay's own vehicle tension (on the ideal winch
or the paper's).

Usage: lumped_replay.py [--cablesim PATH] [--out DIR] [--dt S] [--quick] [--json FILE]
(runs the coupled cases with cablesim into DIR, then the checks and the replays; prints the
tables; README "At sea", "Why a replay finds the along-cable copy worse").
"""
import argparse
import functools
import json
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "sim" / "scenarios"
TOW_OFFSET_M = -30.0  # the tow point behind the ship's reference point (sim/PARAMETERS.md "Ship")
COPY_ANGLE_DEG = 16.5  # the steady tow's departure angle, as tests/py/test_sea.py's copy


@dataclass(frozen=True)
class Cable:
    """sim/PARAMETERS.md, "Cable" and "The elastic cable"."""
    diameter_m: float = 0.004
    density_kgpm3: float = 1300.0
    water_density_kgpm3: float = 1025.0
    gravity_mps2: float = 9.81
    cf: float = 0.003
    cdn: float = 1.2
    cm: float = 1.0
    ea_n: float = 1.0e6
    axial_damping_ns: float = 1.0e4

    @property
    def area_m2(self):
        return np.pi * self.diameter_m**2 / 4.0

    @property
    def mass_kgpm(self):
        return self.density_kgpm3 * self.area_m2

    @property
    def added_kgpm(self):
        return self.cm * self.water_density_kgpm3 * self.area_m2

    @property
    def wet_weight_npm(self):
        return (self.density_kgpm3 - self.water_density_kgpm3) * self.gravity_mps2 * self.area_m2


@dataclass(frozen=True)
class Vehicle:
    """sim/PARAMETERS.md, "UUV" (planar: the speed and depth channels)."""
    mass_kg: float = 360.0  # 300 kg and 60 kg added
    drag_n_per_mps2: float = 34.0
    vertical_drag_n_per_mps2: float = 400.0
    max_thrust_n: float = 489.1
    max_reverse_thrust_n: float = 200.0
    speed_kp: float = 600.0
    speed_ki: float = 150.0
    antiwindup_s: float = 2.0
    feedforward: float = 0.5
    max_vertical_n: float = 500.0
    depth_kp: float = 300.0
    depth_kd: float = 1200.0
    depth_ki: float = 20.0
    depth_m: float = 50.0


def hermite(t, y, tq):
    """Cubic Hermite of samples y (K, ...) at times t, slopes by central differences: the
    value and its derivative at tq (C1, so the prescribed ends have no velocity steps)."""
    dy = np.gradient(y, t, axis=0)
    k = np.clip(np.searchsorted(t, tq, side="right") - 1, 0, len(t) - 2)
    h = t[k + 1] - t[k]
    s = ((tq - t[k]) / h).reshape((-1,) + (1,) * (y.ndim - 1))
    hh = h.reshape(s.shape)
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    val = h00 * y[k] + h10 * hh * dy[k] + h01 * y[k + 1] + h11 * hh * dy[k + 1]
    d00, d10, d01, d11 = 6 * s**2 - 6 * s, 3 * s**2 - 4 * s + 1, -6 * s**2 + 6 * s, 3 * s**2 - 2 * s
    der = (d00 * y[k] + d01 * y[k + 1]) / hh + d10 * dy[k] + d11 * dy[k + 1]
    return val, der


class Tether:
    """C tethers at once (one per case), N segments each; ends prescribed or the vehicle."""

    def __init__(self, cable, x0, v0, l0_m, free_vehicle=None):
        self.cable, self.n = cable, len(l0_m)
        self.x = np.array(x0, dtype=float)  # (C, N+1, 3)
        self.v = np.array(v0, dtype=float)
        self.l0 = np.array(l0_m, dtype=float)  # (N,) the rest of the segments, unstretched
        self.vehicle = free_vehicle
        self.tension = np.zeros((self.x.shape[0], self.n))
        self.int_speed = self.int_depth = None
        self.lcp_unconverged = self.lcp_pivots = 0

    def trim_vehicle(self, speed_cmd, tension_n, thrust_mode):
        """The loops' integrators (or the constant thrust) that hold the vehicle where it is,
        at its speed command, under the pull tension_n along the last segment."""
        vh, x, v = self.vehicle, self.x, self.v
        d = x[:, -1] - x[:, -2]
        f = -np.asarray(tension_n)[:, None] * d / np.linalg.norm(d, axis=1)[:, None]
        thrust = vh.drag_n_per_mps2 * v[:, -1, 0] * np.abs(v[:, -1, 0]) - f[:, 0]
        self.int_speed = (thrust - vh.speed_kp * (speed_cmd - v[:, -1, 0]) + vh.feedforward * f[:, 0]) / vh.speed_ki
        vert = vh.vertical_drag_n_per_mps2 * v[:, -1, 2] * np.abs(v[:, -1, 2]) - f[:, 2]
        ez = -vh.depth_m - x[:, -1, 2]
        self.int_depth = (vert - vh.depth_kp * ez + vh.depth_kd * v[:, -1, 2] + vh.feedforward * f[:, 2]) / vh.depth_ki
        self.thrust_const = thrust if thrust_mode else None
        self.tension[:, -1] = tension_n

    def vehicle_force(self, h, speed_cmd):
        """The vehicle's own forces (thrust, hull drag, depth force), explicit, with the pull
        measured at the step's start; advances the integrators."""
        vh, x, v = self.vehicle, self.x[:, -1], self.v[:, -1]
        d = self.x[:, -1] - self.x[:, -2]
        f = -self.tension[:, -1][:, None] * d / np.linalg.norm(d, axis=1)[:, None]
        if self.thrust_const is not None:
            thrust = self.thrust_const
        else:
            ev = speed_cmd - v[:, 0]
            dem = vh.speed_kp * ev + vh.speed_ki * self.int_speed - vh.feedforward * f[:, 0]
            thrust = np.clip(dem, -vh.max_reverse_thrust_n, vh.max_thrust_n)
            self.int_speed = self.int_speed + h * (ev + (thrust - dem) / (vh.speed_ki * vh.antiwindup_s))
        ez = -vh.depth_m - x[:, 2]
        demz = vh.depth_kp * ez - vh.depth_kd * v[:, 2] + vh.depth_ki * self.int_depth - vh.feedforward * f[:, 2]
        fv = np.clip(demz, -vh.max_vertical_n, vh.max_vertical_n)
        self.int_depth = self.int_depth + h * (ez + (fv - demz) / (vh.depth_ki * vh.antiwindup_s))
        out = np.zeros_like(x)
        out[:, 0] = thrust - vh.drag_n_per_mps2 * v[:, 0] * np.abs(v[:, 0])
        out[:, 2] = fv - vh.vertical_drag_n_per_mps2 * v[:, 2] * np.abs(v[:, 2])
        return out

    def step(self, h, p0, v0, l0_first, l0_first_rate, p_tip=None, v_tip=None, speed_cmd=None):
        """One step of h to the ends' state at its end: the sheave at p0 moving at v0, the first
        segment's unstretched length l0_first (changing at l0_first_rate), the tip prescribed
        (p_tip, v_tip) or the free vehicle (speed_cmd)."""
        cb, x, v, n = self.cable, self.x, self.v, self.n
        c_cases = x.shape[0]
        l0 = np.broadcast_to(self.l0, (c_cases, n)).copy()
        l0[:, 0] = l0_first
        l0dot = np.zeros((c_cases, n))
        l0dot[:, 0] = l0_first_rate
        d = x[:, 1:] - x[:, :-1]
        ln = np.linalg.norm(d, axis=2)
        t = d / ln[..., None]
        lnode = np.zeros((c_cases, n + 1))
        lnode[:, :-1] += 0.5 * l0
        lnode[:, 1:] += 0.5 * l0
        m, ma = cb.mass_kgpm * lnode, cb.added_kgpm * lnode
        tau = np.zeros_like(x)
        tau[:, :-1] += t
        tau[:, 1:] += t
        tau /= np.linalg.norm(tau, axis=2)[..., None]
        vt = np.sum(v * tau, axis=2)
        vnv = v - vt[..., None] * tau
        vn = np.linalg.norm(vnv, axis=2)
        rho, dia = cb.water_density_kgpm3, cb.diameter_m
        cn = 0.5 * rho * dia * cb.cdn * lnode * vn
        ct = 0.5 * rho * np.pi * dia * cb.cf * lnode * np.abs(vt)
        an, at = m + ma + h * cn, m + h * ct  # the implicit drag in the node's inertia
        mom = m[..., None] * v + ma[..., None] * vnv
        mom[..., 2] -= h * cb.wet_weight_npm * lnode
        # B = (M + h C)^-1 per node: B y = y / an + tau (tau . y) (1/at - 1/an); zero at a
        # prescribed end, 1/m at the vehicle
        inv_an, dlt = 1.0 / an, 1.0 / at - 1.0 / an
        inv_an[:, 0] = dlt[:, 0] = 0.0
        if p_tip is not None:
            inv_an[:, -1] = dlt[:, -1] = 0.0
        else:
            inv_an[:, -1], dlt[:, -1] = 1.0 / (self.vehicle.mass_kg + m[:, -1]), 0.0

        def apply_b(y):
            return y * inv_an[..., None] + tau * (np.sum(tau * y, axis=2) * dlt)[..., None]

        vstar = apply_b(mom)
        vstar[:, 0] = v0
        if p_tip is not None:
            vstar[:, -1] = v_tip
        else:
            vstar[:, -1] = v[:, -1] + h * inv_an[:, -1, None] * self.vehicle_force(h, speed_cmd)
        # the tensions, implicit: T = s [k (l - l0) - c l0' + (k h + c) e+], e+ the new extension
        # rate t_i . (v+_{i+1} - v+_i), v+ = v* + h B (axial forces): a tridiagonal system
        k, c = cb.ea_n / l0, cb.axial_damping_ns / l0
        g = k * h + c
        estar = np.sum(t * (vstar[:, 1:] - vstar[:, :-1]), axis=2)
        ta = np.sum(t * tau[:, :-1], axis=2)  # t_i . tau_i
        tb = np.sum(t * tau[:, 1:], axis=2)  # t_i . tau_{i+1}
        tc = np.sum(t[:, :-1] * t[:, 1:], axis=2)  # t_i . t_{i+1}
        diag = -(inv_an[:, 1:] + tb**2 * dlt[:, 1:] + inv_an[:, :-1] + ta**2 * dlt[:, :-1])
        off = tc * inv_an[:, 1:-1] + tb[:, :-1] * ta[:, 1:] * dlt[:, 1:-1]  # (i, i+1) and (i+1, i)
        i = np.arange(n)
        rhs0 = k * (ln - l0) - c * l0dot + g * estar
        # T >= 0 and, where T = 0, the would-be tension <= 0: a linear complementarity problem
        # whose matrix A = I + diag(g h) J B J' is a P-matrix (diag(g h) times an SPD matrix), so
        # it has one solution. While neighbouring segments point the same way A is also an
        # M-matrix, and adding the segments whose would-be tension is positive, starting from
        # those stretched, reaches it in at most N solves (Chandrasekaran's method); where the
        # slack cable folds, Murty's least-index rule (one flip at a time, finite for any
        # P-matrix) finishes. Removing slack segments only, never adding one back, left
        # alternate segments chattering taut and slack from step to step after a slack event.
        full = np.zeros((c_cases, n, n))
        full[:, i, i] = 1.0 - g * h * diag
        full[:, i[:-1], i[:-1] + 1] = -(g * h)[:, :-1] * off
        full[:, i[:-1] + 1, i[:-1]] = -(g * h)[:, 1:] * off
        eye_n = np.eye(n, dtype=bool)[None]
        taut = rhs0 > 0.0
        tol = 1e-9 * (np.abs(rhs0).max(axis=1, keepdims=True) + 1.0)
        for it in range(4 * n):
            a = np.where(taut[:, :, None], full, eye_n)
            ten = np.linalg.solve(a, np.where(taut, rhs0, 0.0)[..., None])[..., 0]
            would = rhs0 - np.einsum("cij,cj->ci", full - eye_n, ten)
            add = ~taut & (would > tol)
            neg = taut & (ten < -tol)
            if it < n and add.any():
                taut |= add
                continue
            bad = add | neg
            if not bad.any():
                break
            hit, first = bad.any(axis=1), np.argmax(bad, axis=1)
            taut[np.flatnonzero(hit), first[hit]] ^= True
            self.lcp_pivots += 1
        else:
            self.lcp_unconverged += 1  # counted and reported; the tensions then clipped at 0
        ten = np.where(taut, np.maximum(ten, 0.0), 0.0)
        fax = np.zeros_like(x)
        fax[:, :-1] += ten[..., None] * t
        fax[:, 1:] -= ten[..., None] * t
        vnew = vstar + h * apply_b(fax)
        xnew = x + h * vnew
        xnew[:, 0] = p0
        if p_tip is not None:
            xnew[:, -1] = p_tip
        self.x, self.v, self.tension = xnew, vnew, ten
        return ten


def read_run(run_dir):
    """A cablesim run's timeseries.csv (a dict of columns) and shapes.csv (the snapshot times
    and the nodes (K, n+1, 3)). Each folder is read once (cached on its resolved path; run_text
    clears the cache when it runs cablesim), so the arrays are shared between callers and
    read-only: copy before changing one, and leave the dict alone."""
    return _read_run(str(Path(run_dir).resolve()))


@functools.lru_cache(maxsize=None)
def _read_run(run_dir):
    ts = np.genfromtxt(Path(run_dir) / "timeseries.csv", delimiter=",", names=True)
    cols = {k: ts[k] for k in ts.dtype.names}
    sh = np.loadtxt(Path(run_dir) / "shapes.csv", delimiter=",", skiprows=1)
    times = np.unique(sh[:, 0])
    nodes = sh[:, 2:5].reshape(len(times), -1, 3)
    for a in (*cols.values(), times, nodes):
        a.flags.writeable = False
    return cols, times, nodes


def steady_tow_point(ts):
    """The tow point without the sea: the ship's reference point on its heading, 30 m aft,
    at the waterline."""
    psi = np.radians(ts["ship_heading_deg"])
    return np.c_[ts["ship_x_m"] + TOW_OFFSET_M * np.cos(psi), ts["ship_y_m"] + TOW_OFFSET_M * np.sin(psi),
                 np.zeros_like(psi)]


def along_unit(ts, angle_deg):
    """The copy's direction: toward the vehicle in the horizontal, angle_deg below it
    (cs_winch_ideal_copy_rate's)."""
    tow = np.c_[ts["tow_x_m"], ts["tow_y_m"]]
    dh = np.c_[ts["uuv_x_m"], ts["uuv_y_m"]] - tow
    dh /= np.linalg.norm(dh, axis=1)[:, None]
    a = np.radians(angle_deg)
    return np.c_[np.cos(a) * dh, -np.sin(a) * np.ones(len(dh))]


CASES = ("none", "heave", "along", "across", "along_only")
CASE_TEXT = {
    "none": "no copy",
    "heave": "the heave paid out (vertical lift)",
    "along": "the along-cable part paid out",
    "across": "the across-cable part only, no payout",
    "along_only": "the along-cable part only, no payout",
}


def case_ends(ts, case):
    """A case's change to the run's ends, from the run's rows: the sheave's displacement
    (K, 3) and the payout added (K,), from the sea's displacement of the tow point split
    along and across the copy's direction u. The copies are displacements -dsp . u (the
    integral of cs_winch_ideal_copy_rate's -v . u)."""
    tow = np.c_[ts["tow_x_m"], ts["tow_y_m"], ts["tow_z_m"]]
    dsp = tow - steady_tow_point(ts)
    u = along_unit(ts, COPY_ANGLE_DEG)
    du = np.sum(dsp * u, axis=1)
    none3, none1 = np.zeros_like(tow), np.zeros(len(tow))
    if case == "heave":
        return none3, dsp[:, 2]  # -dsp . (0, 0, -1)
    if case == "along":
        return none3, -du
    if case == "across":
        return -du[:, None] * u, none1
    if case == "along_only":
        return -(dsp - du[:, None] * u), none1
    if case != "none":
        raise SystemExit(f"unknown case {case!r}: one of {', '.join(CASES)}")
    return none3, none1


def stats(x):
    return {"mean": float(x.mean()), "std": float(x.std()), "max": float(x.max()), "min": float(x.min())}


@dataclass(frozen=True)
class Law:
    """The paper's law as the firmware runs it (firmware/README.md "The law"), in floating
    point: u = limit(K_T (T - T_c) + I, +-rate_max), I <- limit(I + K_I (T - T_c) dt, +-L_s),
    not integrating further into the rate limit; the vehicle's speed command V + limit(K_V
    (L_c - L), +-speed_limit); the winch ideal (tau 0: the command paid out) or the paper's
    (first-order lag tau, acceleration and rate limits)."""
    kt: float = 0.1 * 0.3048 / 4.448222
    ki: float = 0.005 * 0.3048 / 4.448222
    int_limit: float = 0.3048
    rate_max: float = 0.762
    kv: float = 0.01
    speed_limit: float = 1.5 * 0.3048
    winch_tau_s: float = 0.0
    winch_accel_max: float = 0.15


def ramp(t, t0, ramp_s):
    """0 to 1 over ramp_s from t0, quintic (no step in the copy's rate or acceleration)."""
    x = np.clip((t - t0) / ramp_s, 0.0, 1.0)
    return x**3 * (10 - 15 * x + 6 * x**2)


def replay(run_dir, t0, t1, cases=CASES, dt=0.01, tip="prescribed", payout="recorded", law=Law(),
           ramp_s=10.0, cable=Cable(), vehicle=Vehicle()):
    """Replays [t0, t1] of a run from its snapshot at t0, the cases at once; each case's change
    to the ends ramps in over ramp_s (from the recorded state at t0). tip: 'prescribed' (the
    recorded vehicle), 'loops' (free: the simulator's speed and depth loops) or 'thrust'
    (free, constant thrust). payout: 'recorded' (the run's scope) or 'law' (the law on the
    replay's own vehicle tension). Returns times at the 0.1 s ticks, the vehicle's and the
    sheave's tension (C, K) and the vehicle's x relative to the ship (C, K)."""
    ts, snap_t, snap_x = read_run(run_dir)
    j = int(np.argmin(np.abs(snap_t - t0)))
    if abs(snap_t[j] - t0) > 1e-6:
        raise SystemExit(f"{run_dir}: no snapshot at t = {t0} s (snapshots every {snap_t[1] - snap_t[0]:g} s)")
    if tip not in ("prescribed", "loops", "thrust") or payout not in ("recorded", "law"):
        raise SystemExit(f"tip {tip!r} or payout {payout!r} unknown")
    t = ts["t_s"]
    n, nc = snap_x.shape[1] - 1, len(cases)
    k0 = int(np.argmin(np.abs(t - t0)))
    tow = np.c_[ts["tow_x_m"], ts["tow_y_m"], ts["tow_z_m"]]
    ends = [case_ends(ts, c) for c in cases]
    # each change taken from its value at t0 and its window mean (a law's integrator would
    # hold the mean tension; the recorded payout cannot), ramped in
    win = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    dpath = np.stack([e[0] - e[0][win].mean(axis=0) for e in ends], axis=1)  # (K, C, 3)
    dpay = np.stack([e[1] - e[1][win].mean() for e in ends], axis=1)  # (K, C)
    uuv = np.c_[ts["uuv_x_m"], ts["uuv_y_m"], ts["uuv_z_m"]]
    steps_per_tick = int(round(0.1 / dt))
    h = 0.1 / steps_per_tick
    n_ticks = int(round((t1 - t0) / 0.1))
    tq = t0 + h * np.arange(1, n_ticks * steps_per_tick + 1)
    r, rd = ramp(tq, t0, ramp_s), np.gradient(ramp(tq, t0, ramp_s), tq)
    p_tow, v_tow = hermite(t, tow, tq)
    dp, dv = hermite(t, dpath, tq)
    p_s = p_tow[:, None] + r[:, None, None] * dp
    v_s = v_tow[:, None] + r[:, None, None] * dv + rd[:, None, None] * dp
    cp, cv = hermite(t, dpay, tq)
    copy, copy_rate = r[:, None] * cp, r[:, None] * cv + rd[:, None] * cp
    scope_rec, scope_rate_rec = hermite(t, ts["scope_m"], tq)
    p_u, v_u = hermite(t, uuv, tq)
    x0 = np.repeat(snap_x[j][None], nc, axis=0)
    # the nodes' velocities at t0: the sheave's and the vehicle's, blended along the cable
    _, vs0 = hermite(t, tow, np.array([t0]))
    _, vu0 = hermite(t, uuv, np.array([t0]))
    w = np.linspace(0.0, 1.0, n + 1)[None, :, None]
    v0 = np.repeat((1 - w) * vs0[0] + w * vu0[0], nc, axis=0)
    scope0 = ts["scope_m"][k0]
    l0 = np.full(n, scope0 / n)
    rest = scope0 - l0[0]
    free = tip != "prescribed"
    teth = Tether(cable, x0, v0, l0, vehicle if free else None)
    tension_now = np.full(nc, ts["tension_n"][k0])
    if free:
        teth.trim_vehicle(np.full(nc, ts["vehicle_speed_cmd_mps"][k0]), tension_now, tip == "thrust")
    scope = np.full(nc, scope0)
    rate = np.full(nc, ts["payout_rate_mps"][k0])
    integ = np.full(nc, ts["payout_rate_cmd_mps"][k0] - law.kt * (ts["tension_n"][k0] - ts["tension_cmd_n"][k0]))
    veh, shv, vx = (np.zeros((nc, n_ticks)) for _ in range(3))
    for kk in range(n_ticks):
        tk = t0 + 0.1 * kk
        i_row = min(k0 + kk, len(t) - 1)
        e = tension_now - ts["tension_cmd_n"][i_row]
        cmd = np.clip(law.kt * e + integ, -law.rate_max, law.rate_max)
        frozen = (np.abs(cmd) >= law.rate_max) & (np.sign(e) == np.sign(cmd))
        integ = np.where(frozen, integ, np.clip(integ + law.ki * e * 0.1, -law.int_limit, law.int_limit))
        if payout == "recorded":
            speed_cmd = np.full(nc, ts["vehicle_speed_cmd_mps"][i_row])
        else:
            speed_cmd = ts["ship_speed_mps"][i_row] + np.clip(law.kv * (ts["scope_cmd_m"][i_row] - scope),
                                                              -law.speed_limit, law.speed_limit)
        for ss in range(steps_per_tick):
            s = kk * steps_per_tick + ss
            if payout == "law":
                if law.winch_tau_s > 0.0:
                    acc = np.clip((cmd - rate) / law.winch_tau_s, -law.winch_accel_max, law.winch_accel_max)
                    rate = np.clip(rate + h * acc, -law.rate_max, law.rate_max)
                else:
                    rate = cmd
                scope = scope + h * rate
                pay, pay_rate = scope + copy[s], rate + copy_rate[s]
            else:
                scope = np.full(nc, scope_rec[s])
                pay, pay_rate = scope_rec[s] + copy[s], scope_rate_rec[s] + copy_rate[s]
            ten = teth.step(h, p_s[s], v_s[s], pay - rest, pay_rate,
                            None if free else np.repeat(p_u[s][None], nc, axis=0),
                            None if free else np.repeat(v_u[s][None], nc, axis=0), speed_cmd)
        tension_now = ten[:, -1].copy()
        veh[:, kk], shv[:, kk] = ten[:, -1], ten[:, 0]
        vx[:, kk] = teth.x[:, -1, 0] - np.interp(tk + 0.1, t, ts["ship_x_m"])
    if not np.all(np.isfinite(veh)):
        raise SystemExit(f"replay of {run_dir} went non-finite at dt {dt}")
    if teth.lcp_unconverged:
        print(f"replay of {run_dir} {tip}/{payout}: the slack segments' solve did not converge in "
              f"{teth.lcp_unconverged} steps (tensions clipped there; {teth.lcp_pivots} single pivots in all)",
              file=sys.stderr)
    return t0 + 0.1 * np.arange(1, n_ticks + 1), veh, shv, vx


# ---- the coupled runs ----

def scenario_text(name, duration_s):
    """The coupled cases: 'paper' (seastate4.ini as shipped: the paper's law on the paper's
    winch, issue 22's run), and the paper's law in rate mode on the ideal winch without and
    with the along-cable copy (tests/py/test_sea.py's copy_runs), snapshots every 30 s."""
    if name == "paper":
        text = (SCENARIOS / "seastate4.ini").read_text()
    else:
        text = (SCENARIOS / "seastate4_ahc.ini").read_text()
        winch = "model = ideal"
        if name == "law_along":
            winch += f"\nideal_copy_motion = 1\nideal_copy_angle_deg = {COPY_ANGLE_DEG}"
        elif name == "law_heave":
            winch += "\nideal_copy_motion = 1\nideal_copy_angle_deg = 90"
        text = sub(text, r"^model = fast\b.*$", winch)
        text = sub(text, r"^tension_mode = 1\b.*$", "tension_mode = 0")
    return sub(text, r"^duration_s = 600$", f"duration_s = {duration_s:g}")


def sub(text, pattern, repl):
    out, k = re.subn(pattern, repl, text, flags=re.M)
    if k != 1:
        raise SystemExit(f"scenario: pattern {pattern!r} matched {k} times")
    return out


def run_text(cablesim, name, text, out):
    """Writes the scenario text as out/name.ini and runs it into out/name (replacing a run
    there, whose cached read_run is dropped); returns that folder."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ini = out / f"{name}.ini"
    ini.write_text(text)
    _read_run.cache_clear()
    r = subprocess.run([str(cablesim), "run", str(ini), "--out", str(out / name), "--quiet", "--force"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"cablesim {ini}: {r.stderr}")
    return out / name


def run_cablesim(cablesim, name, duration_s, out):
    return run_text(cablesim, name, scenario_text(name, duration_s), out)


def window_stats(t, x, a, b):
    m = (t >= a - 1e-9) & (t <= b + 1e-9)
    return stats(x[m])


# ---- the physics checks ----

def check_steady(cablesim, out, dt=0.01, duration_s=30.0):
    """The calm steady tow (seastate4.ini with hs_m = 0): the coupled run's ends replayed for
    duration_s from its steady start; the lumped tether's end tensions at the end against the
    coupled simulator's (cs_steady_solve's start: 311.38 N at the vehicle, 282.0 N at the
    sheave)."""
    text = sub(scenario_text("paper", duration_s), r"^hs_m = 1\.9\b.*$", "hs_m = 0")
    text = sub(text, r"^transient_s = 60\b", "transient_s = 0")
    calm = run_text(cablesim, "calm", text, out)
    ts, _, _ = read_run(calm)
    tq, veh, shv, _ = replay(calm, 0.0, duration_s, cases=("none",), dt=dt)
    return {"lumped_vehicle_n": float(veh[0, -1]), "lumped_sheave_n": float(shv[0, -1]),
            "coupled_vehicle_n": float(ts["tension_n"][-1]), "coupled_sheave_n": float(ts["tow_tension_n"][-1])}


def check_axial_wave(length_m=100.0, n=50, pretension_n=300.0, cable=Cable(), dt=4e-5, periods=2):
    """A straight, taut tether between fixed ends, no weight, no drag, no damper, started in its
    first axial mode: its period against the continuum's 2 L / c, c = sqrt(EA / mu), and the
    discrete chain's pi l / (c sin(pi / 2N)), l = L / N."""
    cb = Cable(cf=0.0, cdn=0.0, cm=cable.cm, density_kgpm3=cable.density_kgpm3,
               water_density_kgpm3=cable.density_kgpm3, ea_n=cable.ea_n, axial_damping_ns=0.0)
    l0 = np.full(n, length_m / n / (1.0 + pretension_n / cb.ea_n))
    s = np.linspace(0.0, length_m, n + 1)
    amp = 1e-3
    x = np.zeros((1, n + 1, 3))
    x[0, :, 0] = s + amp * np.sin(np.pi * s / length_m)
    teth = Tether(cb, x, np.zeros_like(x), l0)
    mid = n // 2
    steps = int((periods + 0.5) * 2 * length_m / np.sqrt(cb.ea_n / cb.mass_kgpm) / dt)
    disp = np.empty(steps)
    for k in range(steps):
        teth.step(dt, np.zeros(3), np.zeros(3), l0[0], 0.0, np.array([[length_m, 0.0, 0.0]]), np.zeros((1, 3)))
        disp[k] = teth.x[0, mid, 0] - s[mid]
    tt = dt * np.arange(1, steps + 1)
    up = np.flatnonzero((disp[:-1] < 0) & (disp[1:] >= 0))  # the upward zero crossings, interpolated
    tc = tt[up] - disp[up + 1] * dt / (disp[up + 1] - disp[up])
    period = float(np.mean(np.diff(tc)))
    c = np.sqrt(cb.ea_n / cb.mass_kgpm)
    discrete = np.pi * (length_m / n) / (c * np.sin(np.pi / (2 * n)))
    return {"period_s": period, "continuum_s": 2.0 * length_m / c, "discrete_s": float(discrete),
            "wave_speed_mps": float(c), "measured_speed_mps": float(2.0 * length_m / period)}


# ---- the study ----

VARIANT_TEXT = {  # (tip, payout): how much of the loop the replay keeps
    ("prescribed", "recorded"): "vehicle prescribed, payout recorded (issue 22's replay)",
    ("loops", "recorded"): "vehicle free, payout recorded",
    ("prescribed", "law"): "vehicle prescribed, the law pays out",
    ("loops", "law"): "vehicle free, the law pays out (the loops closed)",
}
VARIANTS = tuple(VARIANT_TEXT)


def replay_stats(run_dir, t0, t1, stats_from, cases, dt, tip, payout, law):
    """The cases' tension statistics; for "none" also its correlation with the coupled run's
    vehicle tension and the RMS difference."""
    tq, veh, shv, _ = replay(run_dir, t0, t1, cases=cases, dt=dt, tip=tip, payout=payout, law=law)
    out = {c: {"vehicle": window_stats(tq, veh[i], stats_from, t1),
               "sheave": window_stats(tq, shv[i], stats_from, t1)} for i, c in enumerate(cases)}
    if "none" in cases:
        ts, _, _ = read_run(run_dir)
        m, k = tq >= stats_from - 1e-9, list(cases).index("none")
        rec = np.interp(tq[m], ts["t_s"], ts["tension_n"])
        out["none"]["corr_coupled"] = float(np.corrcoef(veh[k][m], rec)[0, 1])
        out["none"]["rms_diff_n"] = float(np.sqrt(np.mean((veh[k][m] - rec) ** 2)))
    return out


def coupled_stats(run_dir, a, b):
    """The run's tension statistics, and what its loops do with the sheave's along-cable
    motion: the payout rate's least-squares slope on the along-cable copy's rate and their
    correlation, and the vehicle's surge (its x from the ship's) std."""
    ts, _, _ = read_run(run_dir)
    t = ts["t_s"]
    m = (t >= a - 1e-9) & (t <= b + 1e-9)
    cr = np.gradient(case_ends(ts, "along")[1], t)[m]
    pr = ts["payout_rate_mps"][m]
    cr0, pr0 = cr - cr.mean(), pr - pr.mean()
    return {"vehicle": window_stats(t, ts["tension_n"], a, b), "sheave": window_stats(t, ts["tow_tension_n"], a, b),
            "payout_on_copy_slope": float(np.dot(pr0, cr0) / np.dot(cr0, cr0)),
            "payout_copy_corr": float(np.corrcoef(pr, cr)[0, 1]),
            "vehicle_surge_std_m": float((ts["uuv_x_m"] - ts["ship_x_m"])[m].std())}


def study(cablesim, out, dt=0.01, quick=False, log=print):
    """The checks, the coupled runs and the replays; returns every number as one dict."""
    out = Path(out)
    res = {"dt_s": dt, "checks": {}}
    res["checks"]["axial_wave"] = check_axial_wave()
    log(f"axial wave: {res['checks']['axial_wave']}")
    res["checks"]["steady"] = check_steady(cablesim, out / "checks", dt=dt, duration_s=20.0 if quick else 30.0)
    log(f"steady tow: {res['checks']['steady']}")
    # the runs and windows: issue 22's (seastate4.ini, 420..600 s) and tests/py/test_sea.py's
    # (the law on the ideal winch, 300 s: its last 180 s), the first 10 s of each replay the
    # copy's ramp, left out of the statistics
    specs = [("paper", 600.0, 420.0, 600.0, Law(winch_tau_s=5.0)), ("law", 300.0, 120.0, 300.0, Law())]
    if quick:
        specs = [("law", 150.0, 120.0, 150.0, Law())]
    res["runs"] = {}
    for name, dur, t0, t1, law in specs:
        run_dir = run_cablesim(cablesim, name, dur, out / "runs")
        a = t0 + 10.0
        r = {"window_s": [a, t1], "replay_from_s": t0, "coupled": {"none": coupled_stats(run_dir, a, t1)}}
        if name == "law":
            for copy, cname in (("along", "law_along"), ("heave", "law_heave")):
                r["coupled"][copy] = coupled_stats(run_cablesim(cablesim, cname, dur, out / "runs"), a, t1)
        cases = ("none", "along", "heave") if quick else CASES
        r["replays"] = {}
        for tip, payout in (VARIANTS[::3] if quick else VARIANTS):
            vc = cases if (tip, payout) == VARIANTS[0] else ("none", "along", "heave")
            if name == "paper" and (tip, payout) == ("loops", "law"):
                # the heave copy on the paper's winch with the loops closed pays out metres of
                # slack that the slow winch takes back late: this model did not resolve it (its
                # slack segments' solve failed to converge at 2598 steps and the tension
                # diverged), so that cell stays empty
                vc = ("none", "along")
            r["replays"][f"{tip}/{payout}"] = replay_stats(run_dir, t0, t1, a, vc, dt, tip, payout, law)
            log(f"{name} {tip}/{payout}: " + ", ".join(
                f"{c} {v['vehicle']['std']:.2f}" for c, v in r["replays"][f"{tip}/{payout}"].items()))
        res["runs"][name] = r
    return res


def tables(res):
    """The study's tables in Markdown."""
    lines = []
    ck = res["checks"]
    aw, st = ck["axial_wave"], ck["steady"]
    lines += ["Checks:", "",
              f"- axial wave: first mode of a taut 100 m tether between fixed ends {aw['period_s'] * 1e3:.4f} ms, "
              f"2 L / c = {aw['continuum_s'] * 1e3:.4f} ms (c = sqrt(EA/mu) = {aw['wave_speed_mps']:.0f} m/s; "
              f"measured {aw['measured_speed_mps']:.0f} m/s)",
              f"- steady tow (calm, the coupled run's ends): vehicle {st['lumped_vehicle_n']:.2f} N against "
              f"{st['coupled_vehicle_n']:.2f} N, sheave {st['lumped_sheave_n']:.2f} N against "
              f"{st['coupled_sheave_n']:.2f} N",
              ""]
    for name, r in res["runs"].items():
        a, b = r["window_s"]
        title = {"paper": "seastate4.ini (the paper's law, the paper's winch)",
                 "law": "the paper's law on the ideal winch (tests/py/test_sea.py's runs)"}[name]
        lines += [f"{title}, {a:g}..{b:g} s, vehicle prescribed, payout recorded (issue 22's replay):", "",
                  "| case | vehicle std / max | sheave std / max |", "|---|---:|---:|"]
        c0 = r["coupled"]["none"]
        fr = r["replays"]["prescribed/recorded"]["none"]
        lines[-2:-2] = [f"(the run's payout rate on the along-cable copy's rate: slope "
                        f"{c0['payout_on_copy_slope']:.3f}, "
                        f"correlation {c0['payout_copy_corr']:.3f}; the vehicle's surge std "
                        f"{c0['vehicle_surge_std_m']:.3f} m; the replay without a copy against the run: correlation "
                        f"{fr['corr_coupled']:.3f}, RMS difference {fr['rms_diff_n']:.2f} N)", ""]
        lines.append(f"| the coupled run itself | {c0['vehicle']['std']:.2f} / {c0['vehicle']['max']:.1f} N | "
                     f"{c0['sheave']['std']:.2f} / {c0['sheave']['max']:.1f} N |")
        for c, v in r["replays"]["prescribed/recorded"].items():
            lines.append(f"| {CASE_TEXT[c]} | {v['vehicle']['std']:.2f} / {v['vehicle']['max']:.1f} N | "
                         f"{v['sheave']['std']:.2f} / {v['sheave']['max']:.1f} N |")
        lines += ["", f"{title}, {a:g}..{b:g} s, vehicle tension std (max) by how much of the loop the replay keeps:",
                  "", "| replay | no copy | along-cable copy | heave copy | along / none |",
                  "|---|---:|---:|---:|---:|"]
        rows = [(VARIANT_TEXT[tuple(k.split("/"))], v) for k, v in r["replays"].items()]
        if len(r["coupled"]) == 3:
            rows.append(("the coupled simulator", r["coupled"]))
        for label, v in rows:
            cell = [f"{v[c]['vehicle']['std']:.2f} ({v[c]['vehicle']['max']:.0f}) N" if c in v else "not resolved"
                    for c in ("none", "along", "heave")]
            ratio = v["along"]["vehicle"]["std"] / v["none"]["vehicle"]["std"]
            lines.append(f"| {label} | {' | '.join(cell)} | {ratio:.2f} |")
        lines.append("")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--cablesim", default=str(ROOT / "build" / "bin" / "cablesim"),
                    help="the simulator (default %(default)s)")
    ap.add_argument("--out", default=str(ROOT / "build" / "lumped_replay"),
                    help="the runs' folder (default %(default)s)")
    ap.add_argument("--dt", type=float, default=0.01,
                    help="the replay's step, dividing 0.1 s (default %(default)s s)")
    ap.add_argument("--quick", action="store_true", help="the short version: the law's run, 30 s, three cases")
    ap.add_argument("--json", help="also write every number into this file")
    args = ap.parse_args(argv)
    if not (0.0 < args.dt <= 0.1) or abs(0.1 / args.dt - round(0.1 / args.dt)) > 1e-9:
        ap.error(f"--dt {args.dt}: must divide 0.1 s")
    if not Path(args.cablesim).exists():
        ap.error(f"--cablesim {args.cablesim}: not found (make build/bin/cablesim)")
    res = study(args.cablesim, args.out, dt=args.dt, quick=args.quick, log=lambda s: print(s, file=sys.stderr))
    print(tables(res))
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
