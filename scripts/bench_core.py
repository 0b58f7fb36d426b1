#!/usr/bin/env python3
"""Benchmark: trim + linearize + modes for the A310, symflight vs a hand-written baseline.

The baseline is what users write by hand today: the same longitudinal equations in
numpy, ``scipy.optimize.fsolve`` for the trim and central finite differences for A
and B.  Printed side by side with ratios:

* in-process median wall time of trim + linearize + modes (target: symflight ≤ 5 ms; issue
  9: ≤ 1.0× the baseline), the two measured in turn in the same loop;
* a cold shell: ``symflight linearize aircraft/a310.yaml -c V=250 -c H=4000``
  (target ≤ 1.5 s) beside ``python scripts/bench_core.py --baseline-once``, and beside a
  bare CasADi script doing the same work (``--bare-casadi-once``: the equations written
  directly in CasADi, Newton, exact A and B, eigenvalues; target ≤ 1.3×), and beside the
  same script taking the deck's numbers from ``a310.yaml`` with PyYAML (``--bare-yaml-once``:
  what symflight also does; the first one has them written in);
* a cold ``symflight --help`` (target < 0.15 s).

Run: ``python scripts/bench_core.py [--repeat 200]``.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np

# (os.path, not pathlib, and the harness's modules imported where used: the bare scripts
# import nothing a user's script would not)
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DECK = os.path.join(ROOT, "aircraft", "a310.yaml")
G = 9.80665

# ------------------------------------------------------------------ the hand-written baseline
P = dict(
    m=120000.0,
    Iyy=9.72e6,
    S=260.0,
    c=6.61,
    Vref=250.0,
    CD0=0.0175,
    k1=0.0,
    k2=0.06,
    CL0=0.0,
    CLa=4.982,
    CLq=-0.35,
    CLde=0.435,
    Cm0=-0.025,
    Cma=-1.246,
    Cmq=-7.5,
    Cmad=-2.5,
    Cmde=-1.46,
    Tmax=240000.0,
    rho0=1.225,
    V0=250.0,
    nV=0.0,
    nrho=1.0,
    aF=np.radians(-2.0),
    xF=0.5,
    zF=2.0,
)


#: where the deck file holds each of the numbers of P
DECK_KEYS = {
    "m": "mass.m", "Iyy": "mass.Iyy", "S": "geometry.S", "c": "geometry.c",
    "Vref": "aero.rates.speed", "CD0": "aero.CD.zero", "k1": "aero.CD.k1", "k2": "aero.CD.k2",
    "CL0": "aero.CL.zero", "CLa": "aero.CL.alpha", "CLq": "aero.CL.q",
    "CLde": "aero.CL.elevator", "Cm0": "aero.Cm.zero", "Cma": "aero.Cm.alpha",
    "Cmq": "aero.Cm.q", "Cmad": "aero.Cm.alphadot", "Cmde": "aero.Cm.elevator",
    "Tmax": "propulsion.T_max", "rho0": "propulsion.rho_0", "V0": "propulsion.V_0",
    "nV": "propulsion.n_V", "nrho": "propulsion.n_rho", "aF": "propulsion.alpha_F",
    "xF": "propulsion.x_F", "zF": "propulsion.z_F",
}  # fmt: skip


def rho_isa(H: float) -> float:
    T = 288.15 - 0.0065 * H
    return 1.225 * (T / 288.15) ** (G / (287.05287 * 0.0065) - 1.0)


def a310(x, u, sin, cos, p=P):
    """The A310 longitudinal equations as users write them, for numpy or CasADi (the list
    of the six derivatives; ``sin``, ``cos`` of the library; ``p`` the numbers)."""
    V, gam, q, alpha, H = x[0], x[1], x[2], x[3], x[4]
    thr, de = u[0], u[1]
    rho = rho_isa(H)
    qbar = 0.5 * rho * V**2
    T = thr * p["Tmax"] * (rho / p["rho0"]) ** p["nrho"] * (V / p["V0"]) ** p["nV"]
    CL = p["CL0"] + p["CLa"] * alpha + p["CLde"] * de + p["CLq"] * q * p["c"] / p["Vref"]
    L = qbar * p["S"] * CL
    D = qbar * p["S"] * (p["CD0"] + p["k1"] * CL + p["k2"] * CL**2)
    gdot = (L + T * sin(alpha + p["aF"])) / (p["m"] * V) - G * cos(gam) / V
    ad = q - gdot
    Cm = (
        p["Cm0"]
        + p["Cma"] * alpha
        + p["Cmde"] * de
        + p["Cmq"] * q * p["c"] / p["Vref"]
        + p["Cmad"] * ad * p["c"] / p["Vref"]
    )
    MF = (p["zF"] * np.cos(p["aF"]) + p["xF"] * np.sin(p["aF"])) * T
    return [
        (T * cos(alpha + p["aF"]) - D) / p["m"] - G * sin(gam),
        gdot,
        (qbar * p["S"] * p["c"] * Cm + MF) / p["Iyy"],
        ad,
        V * sin(gam),
        V * cos(gam),
    ]


def f_baseline(x: np.ndarray, u: np.ndarray) -> np.ndarray:
    return np.array(a310(x, u, np.sin, np.cos))


def baseline(V: float = 250.0, H: float = 4000.0):
    from scipy.optimize import fsolve

    def res(z):
        x = np.array([V, 0.0, 0.0, z[0], H, 0.0])
        return f_baseline(x, np.array([z[1], z[2]]))[:3]

    z = fsolve(res, [0.05, 0.5, 0.0], xtol=1e-12)
    x0, u0 = np.array([V, 0.0, 0.0, z[0], H, 0.0]), np.array([z[1], z[2]])
    A, B = np.zeros((6, 6)), np.zeros((6, 2))
    for j in range(6):
        h = 1e-6 * max(1.0, abs(x0[j]))
        e = np.zeros(6)
        e[j] = h
        A[:, j] = (f_baseline(x0 + e, u0) - f_baseline(x0 - e, u0)) / (2 * h)
    for j in range(2):
        h = 1e-6
        e = np.zeros(2)
        e[j] = h
        B[:, j] = (f_baseline(x0, u0 + e) - f_baseline(x0, u0 - e)) / (2 * h)
    sel = [0, 1, 2, 3, 4]
    eig = np.linalg.eig(A[np.ix_(sel, sel)])
    return z, A, B, eig


def casadi_equations(p=P):
    """The A310 equations of :func:`a310` as CasADi expressions: (x, u, f)."""
    import casadi as ca

    x, u = ca.SX.sym("x", 6), ca.SX.sym("u", 2)
    return x, u, ca.vertcat(*a310(x, u, ca.sin, ca.cos, p))


def deck_numbers(path: str = DECK) -> dict[str, float]:
    """The numbers of :data:`P` read from the deck file as a user's script would: PyYAML's
    C loader, the number before the unit (degrees to radians), no checks."""
    import yaml

    with open(path, encoding="utf-8") as fh:
        tree = yaml.load(fh, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))

    def num(value: object) -> float:
        text = str(value).split()
        return float(np.radians(float(text[0])) if text[1:] == ["deg"] else float(text[0]))

    def at(path: str) -> float:
        node = tree
        for part in path.split("."):
            node = node.get(part, 0) if isinstance(node, dict) else 0
        return num(node)

    return {k: at(path) for k, path in DECK_KEYS.items()}


def bare_casadi(p=P) -> tuple[np.ndarray, np.ndarray]:
    """The floor of a cold command: the same equations written directly in CasADi, a
    Newton trim on the symbolic residual, exact A and B, eigenvalues — no deck, no checks."""
    import casadi as ca

    x, u, f = casadi_equations(p)
    z = ca.SX.sym("z", 3)
    at = ca.vertcat(250.0, 0, 0, z[0], 4000.0, 0, z[1], z[2])  # (x, u) of the trim
    r = ca.substitute(f[:3], ca.vertcat(x, u), at)
    step = ca.Function("step", [z], [z - ca.solve(ca.jacobian(r, z), r)])
    jac = ca.Function("AB", [x, u], [ca.jacobian(f, x), ca.jacobian(f, u)])
    zk = np.array([0.05, 0.5, 0.0])
    for _ in range(20):
        zk = np.asarray(step(zk)).ravel()
    A, B = (np.asarray(M) for M in jac([250.0, 0, 0, zk[0], 4000.0, 0], zk[1:]))
    return zk, np.linalg.eigvals(A[:5, :5])


# ------------------------------------------------------------------ measurements
def median_ms(fns, repeat: int) -> list[float]:
    """Median wall times (ms) of ``fns``, run in turn ``repeat`` times: interleaved, so
    that a busy spell of a shared machine slows all of them alike (the ratio holds)."""
    import statistics  # (here and below: the bare scripts import none of the harness)

    for fn in fns:
        fn()  # warm
    times: list[list[float]] = [[] for _ in fns]
    for _ in range(repeat):
        for fn, spent in zip(fns, times, strict=True):
            t = time.perf_counter()
            fn()
            spent.append(time.perf_counter() - t)
    return [1e3 * statistics.median(spent) for spent in times]


def cold(cmds: dict[str, list[str]], repeat: int) -> tuple[dict[str, float], dict[str, list]]:
    """Median wall time of each command, a fresh process each run; the commands take turns
    (one run of each per round), so that a load on the machine falls on all of them alike.
    Also returns every round's wall times, and under ``"<name> cpu"`` its CPU times (user +
    system of the process: what a load on the machine changes least)."""
    import resource
    import statistics
    import subprocess

    times: dict[str, list[float]] = {name: [] for name in cmds}
    times.update({f"{name} cpu": [] for name in cmds})
    for _ in range(repeat):
        for name, cmd in cmds.items():
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT)
            times[name].append(time.perf_counter() - t)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime
            times[f"{name} cpu"].append(cpu)
    return {name: statistics.median(times[name]) for name in cmds}, times


def ratio(times: dict[str, list], a: str, b: str) -> float:
    """The median over rounds of a's time / b's time in the same round."""
    import statistics

    return statistics.median(x / y for x, y in zip(times[a], times[b], strict=True))


def six_dof_ms(repeat: int) -> tuple[float, float]:
    """Median ms of trim + linearize (12 states) + modes of the 6-DOF model: level, 30° bank."""
    import symflight as sf

    model = sf.build_model(sf.load_deck(DECK), "six_dof")

    def level():
        return sf.modes(sf.linearize(sf.trim(model, V=250, H=4000)))

    def turn():
        return sf.modes(sf.linearize(sf.trim(model, V=250, H=4000, phi=math.radians(30))))

    return tuple(median_ms([level, turn], repeat))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=200)
    parser.add_argument("--cold-repeat", type=int, default=9)
    parser.add_argument("--baseline-once", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--bare-casadi-once", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--bare-yaml-once", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.baseline_once:
        z, A, B, eig = baseline()
        print(z, eig[0])
        return
    if args.bare_casadi_once:
        print(*bare_casadi())
        return
    if args.bare_yaml_once:
        print(*bare_casadi(deck_numbers()))
        return

    import symflight as sf

    model = sf.build_model(sf.load_deck(DECK))

    def ours():
        op = sf.trim(model, V=250, H=4000)
        return sf.modes(sf.linearize(op))

    op = sf.trim(model, V=250, H=4000)
    lin = sf.linearize(op, list(model.state_names))
    z, A_fd, B_fd, _ = baseline()
    err = np.max(np.abs(A_fd - lin.A) / np.maximum(np.abs(lin.A), 1e-6 * np.abs(lin.A).max()))

    t_ours, t_base = median_ms([ours, baseline], args.repeat)
    t_six = six_dof_ms(args.repeat)
    # what a user's install has: bytecode for every module (the sandbox may set
    # PYTHONDONTWRITEBYTECODE, and then an editable install would compile on every start)
    import compileall

    for folder in (os.path.dirname(sf.__file__), os.path.join(ROOT, "scripts")):
        compileall.compile_dir(folder, quiet=1)
    exe = [sys.executable, "-m", "symflight"]
    medians, runs = cold(
        {
            "ours": [*exe, "linearize", str(DECK), "-c", "V=250", "-c", "H=4000"],
            "base": [sys.executable, __file__, "--baseline-once"],
            "bare": [sys.executable, __file__, "--bare-casadi-once"],
            "bare_yaml": [sys.executable, __file__, "--bare-yaml-once"],
            "help": [*exe, "--help"],
        },
        args.cold_repeat,
    )
    c_ours, c_base, c_bare, c_help = (medians[k] for k in ("ours", "base", "bare", "help"))

    print(
        f"machine: {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}, Python "
        f"{sys.version.split()[0]}; cold runs with .pyc files, {args.cold_repeat} rounds"
    )
    print(f"{'':42}{'symflight':>12}{'baseline':>14}{'ratio':>9}   (symflight / baseline)")
    print(
        f"{'in-process trim+linearize+modes (median)':42}{t_ours:>10.2f}ms{t_base:>12.2f}ms"
        f"{t_ours / t_base:>8.2f}x   fsolve + FD; target <= 1.0x"
    )
    print(
        f"{'… the 6-DOF model, level and in a turn':42}{t_six[0]:>10.2f}ms{t_six[1]:>12.2f}ms"
        f"{'':>9}   (both symflight) target <= 5 ms"
    )
    print(
        f"{'cold shell, whole command (median)':42}{c_ours:>11.2f}s{c_base:>13.2f}s"
        f"{ratio(runs, 'ours', 'base'):>8.2f}x   fsolve + FD script; target <= 1.5 s"
    )
    print(
        f"{'cold, bare CasADi script doing the same':42}{c_ours:>11.2f}s{c_bare:>13.2f}s"
        f"{ratio(runs, 'ours', 'bare'):>8.2f}x   (symflight / bare) target <= 1.3x"
    )
    print(
        f"{'  the same reading a310.yaml (PyYAML)':42}{c_ours:>11.2f}s"
        f"{medians['bare_yaml']:>13.2f}s{ratio(runs, 'ours', 'bare_yaml'):>8.2f}x"
    )
    cpu = {k: 1e3 * min(v) for k, v in runs.items() if k.endswith(" cpu")}
    print(
        f"{'  CPU time (user+sys, least of the rounds)':42}{cpu['ours cpu']:>10.0f}ms"
        f"{cpu['bare cpu']:>12.0f}ms{ratio(runs, 'ours cpu', 'bare cpu'):>8.2f}x   "
        f"(median of the rounds' ratios; reading a310.yaml: "
        f"{ratio(runs, 'ours cpu', 'bare_yaml cpu'):.2f}x)"
    )
    best = {k: min(v) for k, v in runs.items()}
    print(
        f"{'  (best of ' + str(args.cold_repeat) + ' rounds)':42}{best['ours']:>11.2f}s"
        f"{best['bare']:>13.2f}s{best['ours'] / best['bare']:>8.2f}x"
    )
    print(f"{'cold symflight --help':42}{c_help:>11.2f}s{'':>13}{'':>9}   target < 0.15 s")
    print(
        f"baseline FD error in A vs exact: {err:.1e} (scaled); trim alpha differs by "
        f"{abs(z[0] - op.states['alpha']):.1e} rad (baseline ISA is troposphere-only)"
    )


if __name__ == "__main__":
    main()
