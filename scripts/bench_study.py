#!/usr/bin/env python3
"""Benchmark of ``symflight study`` on the 10 000-point A310 grid (V 100…300 m/s × H 0…10 000 m).

One run prints:

* whole processes from a cold shell: (a) a plain loop written here — the A310
  equations in numpy, ``scipy.optimize.fsolve`` per point (from a fixed guess, and
  for information started from the previous point's solution), central differences
  for A and B, ``numpy.linalg.eig`` — and (b) ``symflight study`` on the same grid
  (table written, no plots) with its native code cached, as every run after the
  first; both times and the ratio (target ≥ 20×); for information the first run
  (which compiles the native code) and a run in CasADi's VM; and the largest
  difference between their short-period ω_n;
* in process (no files): the study's computation of what the target lists —
  trim + A/B + modes + Levels (``outputs: [trim, modes, flying_qualities]``) —
  against a bare CasADi ``map`` + Newton loop over the same residual in CasADi's VM
  (target: within 2×); for information the same computation in the VM, and the
  full-output study (with approximations); all are timed in turns (best of N each)
  so that the machine's noise falls on all of them alike;
* whole processes against the bare floor on the same path (``--floor-once``, :func:`floor_once`:
  the deck read with PyYAML, the same equations written directly in CasADi, the Newton step
  and A, B compiled to C as symflight compiles its own — CasADi's VM under
  ``SYMFLIGHT_NATIVE=off`` — mapped over the grid, batched eigenvalues, one Parquet file of
  the study's shape from Arrow buffers) at 10 000 and 100 000 points, natively and in the
  VM, run in turns, with whether pandas is installed (target: the study within 1.5×;
  ``--floor``: only these);
* with ``--million``: a 1 000 000-point study as a whole process, its time and the
  peak memory of its process tree (target: < 2 GB);
* with ``--scaling`` (only this): whole ``symflight study`` processes (trim, modes, Levels;
  default workers; chunks of 10 000 points streamed to the table) at 10⁴, 10⁵, 10⁶ and, with
  ``--ten-million``, 10⁷ points: seconds, µs per point, the marginal µs per point added
  since the size before and its ratio to the step before's (linear cost: flat), peak
  resident memory of the process tree and its ratio to the 10⁴ run's (bounded by the chunk
  size: flat once the worker processes run, from 10⁵ points), each beside the bare floor
  of the same size (up to 10⁶; it holds the whole grid in memory); at 10⁶ also one worker
  against the default (the parallel speed-up);
* the core count.

Run: ``python scripts/bench_study.py [--repeat 3] [--million] [--in-process] [--floor]``
(``--in-process``: only the in-process figures; ``--floor``: only the floor's), or
``python scripts/bench_study.py --scaling [--ten-million]``.
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np

if __name__ != "__main__" or sys.argv[1:2] != ["--floor-once"]:
    # the harness's modules; a floor process (--floor-once) imports only what it uses
    import argparse
    import subprocess
    import tempfile
    import time
    from pathlib import Path

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DECK = os.path.join(ROOT, "aircraft", "a310.yaml")
G = 9.80665
NV, NH = 100, 100

# ------------------------------------------------------------------ the plain loop (a)
# The plain equations, written once for both benchmarks (scripts/bench_core.py): the A310
# longitudinal model as users write it, troposphere-only ISA (the grid stays below 11 km).
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_core import f_baseline as f_plain  # noqa: E402

LIMITS = {
    "alpha": (math.radians(-10), math.radians(20)),
    "throttle": (0.0, 1.0),
    "elevator": (math.radians(-20), math.radians(20)),
}


def plain_point(V: float, H: float, z0) -> tuple[np.ndarray, float]:
    """fsolve trim, limits, central-difference A and B, eigenvalues: one point."""
    from scipy.optimize import fsolve

    def res(z):
        return f_plain(np.array([V, 0.0, 0.0, z[0], H, 0.0]), np.array([z[1], z[2]]))[:3]

    z, _, ier, _ = fsolve(res, z0, xtol=1e-12, full_output=True)
    inside = all(
        lo - 1e-9 <= v <= hi + 1e-9 for v, (lo, hi) in zip(z, LIMITS.values(), strict=True)
    )
    if ier != 1 or not inside:
        return z, math.nan
    x0, u0 = np.array([V, 0.0, 0.0, z[0], H, 0.0]), np.array([z[1], z[2]])
    A, B = np.zeros((6, 6)), np.zeros((6, 2))
    for j in range(6):
        e = np.zeros(6)
        e[j] = h = 1e-6 * max(1.0, abs(x0[j]))
        A[:, j] = (f_plain(x0 + e, u0) - f_plain(x0 - e, u0)) / (2 * h)
    for j in range(2):
        e = np.zeros(2)
        e[j] = h = 1e-6
        B[:, j] = (f_plain(x0, u0 + e) - f_plain(x0, u0 - e)) / (2 * h)
    lam, _ = np.linalg.eig(A[:5, :5])
    return z, float(np.abs(lam[np.argmax(np.abs(lam))]))  # the short period is the fastest


def plain_loop(out: str | None, warm: bool) -> None:
    Vs, Hs = np.linspace(100, 300, NV), np.linspace(0, 10000, NH)
    wn = np.full((NV, NH), np.nan)
    for j, H in enumerate(Hs):
        z = np.array([0.05, 0.5, 0.0])
        for i, V in enumerate(Vs):
            znew, wn[i, j] = plain_point(V, H, z if warm else np.array([0.05, 0.5, 0.0]))
            if warm and np.isfinite(znew).all():
                z = znew
    if out:
        np.save(out, wn)


# ------------------------------------------------------------------ helpers
STUDY = """aircraft: {deck}
grid:
  V: {{from: 100, to: 300, num: {nv}}}
  H: {{from: 0, to: 10000, num: {nh}}}
outputs: [{outputs}]
"""
FULL = "trim, modes, approximations, flying_qualities"
#: what the in-process target lists: trim + A/B + modes + Levels
TARGET = "trim, modes, flying_qualities"


#: how the floor's C is compiled: as symflight.analysis.native compiles a study's (no fused
#: multiply-add, so that it rounds as CasADi's VM does)
FLOOR_FLAGS = ("-O2", "-ffp-contract=off", "-fPIC", "-shared")
#: the floor's map block (symflight.analysis.native.Mapped.BLOCK)
FLOOR_BLOCK = 256
#: the floor's trim limits: alpha, throttle, elevator (the deck's)
FLOOR_LIMITS = np.array(
    [[math.radians(-10), 0.0, math.radians(-20)], [math.radians(20), 1.0, math.radians(20)]]
)


def floor_native(fns: list) -> list | None:
    """``fns`` compiled to C in one library (CasADi's code generator, the C compiler, the
    flags of symflight.analysis.native) and cached by a hash of the Functions, CasADi's version,
    the compiler and the flags in ``$SYMFLIGHT_CACHE_DIR/native`` — as symflight caches a
    study's; None under ``SYMFLIGHT_NATIVE=off`` or without a C compiler (the VM runs)."""
    import hashlib

    import casadi as ca

    if os.environ.get("SYMFLIGHT_NATIVE", "auto").strip().lower() in ("off", "0", "no", "false"):
        return None
    path = os.environ.get("PATH", "").split(os.pathsep)
    found = [os.path.join(d, c) for c in ("cc", "gcc") for d in path]
    cc = os.environ.get("CC") or next((f for f in found if os.access(f, os.X_OK)), None)
    if not cc:
        return None
    h = hashlib.sha256()
    for part in [fn.serialize() for fn in fns] + [ca.__version__, cc, " ".join(FLOOR_FLAGS)]:
        h.update(part.encode() + b"\0")
    root = os.environ.get("SYMFLIGHT_CACHE_DIR") or os.path.expanduser("~/.cache/symflight")
    folder = os.path.join(root, "native")
    lib = os.path.join(folder, f"floor-{h.hexdigest()[:24]}.so")
    if not os.path.exists(lib):
        import shutil
        import subprocess
        import tempfile

        os.makedirs(folder, exist_ok=True)
        work = tempfile.mkdtemp(prefix=".build-", dir=folder)
        gen = ca.CodeGenerator("floor.c", {"with_header": False})
        for fn in fns:
            gen.add(fn)
        gen.generate(f"{work}{os.sep}")
        tmp = os.path.join(work, "floor.so")
        src = os.path.join(work, "floor.c")
        subprocess.run([cc, *FLOOR_FLAGS, src, "-o", tmp, "-lm"], check=True)
        os.replace(tmp, lib)
        shutil.rmtree(work, ignore_errors=True)
    return [ca.external(fn.name(), lib) for fn in fns]


def floor_functions():
    """The floor's two Functions of (z = alpha, throttle, elevator; c = V, H) from the deck's
    numbers (read with PyYAML, :func:`bench_core.deck_numbers`): the Newton step with the
    residual's largest element, and the exact A (5x5) and B (5x2) at the trim."""
    import casadi as ca
    from bench_core import casadi_equations, deck_numbers

    x, u, f = casadi_equations(deck_numbers())
    z, c = ca.SX.sym("z", 3), ca.SX.sym("c", 2)
    at = ca.vertcat(c[0], 0, 0, z[0], c[1], 0, z[1], z[2])
    r = ca.substitute(f[:3], ca.vertcat(x, u), at)
    step = ca.Function(
        "floor_step", [z, c], [ca.vertcat(z - ca.solve(ca.jacobian(r, z), r), ca.mmax(ca.fabs(r)))]
    )
    A = ca.substitute(ca.jacobian(f, x)[:5, :5], ca.vertcat(x, u), at)
    B = ca.substitute(ca.jacobian(f, u)[:5, :], ca.vertcat(x, u), at)
    lin = ca.Function("floor_lin", [z, c], [ca.densify(ca.vertcat(ca.vec(A.T), ca.vec(B.T)))])
    fns = [step, lin]
    return floor_native(fns) or fns


def floor_solve(step, lin, C: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newton on every point of the grid ``C`` (n, 2), blocks of the mapped step through
    zero-copy buffers, from a fixed start, until the residual is below 1e-13 (at most 30
    steps); then the mapped A, B.  Returns z (n, 3), the residual (n,), A|B (n, 35)."""
    n, block = len(C), FLOOR_BLOCK
    m = -(-n // block) * block
    Cp = np.ascontiguousarray(np.concatenate([C, np.repeat(C[-1:], m - n, axis=0)]))
    Z = np.tile([0.05, 0.5, 0.0], (m, 1))
    out, AB = np.empty((m, 4)), np.empty((m, 35))
    (sbuf, strig), (lbuf, ltrig) = step.map(block).buffer(), lin.map(block).buffer()
    for s in range(0, m, block):
        zb, cb, ob = Z[s : s + block], Cp[s : s + block], out[s : s + block]
        sbuf.set_arg(0, memoryview(zb))
        sbuf.set_arg(1, memoryview(cb))
        sbuf.set_res(0, memoryview(ob))
        for _ in range(30):
            strig()
            if not np.nanmax(ob[:, 3]) > 1e-13:
                break
            zb[:] = ob[:, :3]
        lbuf.set_arg(0, memoryview(zb))
        lbuf.set_arg(1, memoryview(cb))
        lbuf.set_res(0, memoryview(AB[s : s + block]))
        ltrig()
    return Z[:n], out[:n, 3], AB[:n]


def floor_figures(eig: np.ndarray) -> dict[str, np.ndarray]:
    """Each eigenvalue's (not a labelled mode's) figures: 6 numbers each."""
    re, wn = eig.real, np.abs(eig)
    with np.errstate(divide="ignore", invalid="ignore"):
        cols = {}
        for k in range(eig.shape[1]):
            cols[f"eig{k + 1}.wn"] = wn[:, k]
            cols[f"eig{k + 1}.zeta"] = -re[:, k] / wn[:, k]
            cols[f"eig{k + 1}.period"] = np.where(
                eig[:, k].imag != 0, 2 * np.pi / np.abs(eig[:, k].imag), np.nan
            )
            cols[f"eig{k + 1}.settling_time"] = np.where(re[:, k] < 0, -4.0 / re[:, k], np.nan)
            cols[f"eig{k + 1}.time_to_half"] = np.where(re[:, k] < 0, -np.log(2) / re[:, k], np.nan)
            cols[f"eig{k + 1}.time_to_double"] = np.where(
                re[:, k] > 0, np.log(2) / re[:, k], np.nan
            )
    return cols


def floor_arrays(cols: dict[str, np.ndarray], ok: np.ndarray) -> dict:
    """The Arrow arrays of the floor's columns, from their buffers (NaN as null)."""
    import pyarrow as pa

    def bits(flags: np.ndarray):
        return pa.py_buffer(np.packbits(flags, bitorder="little"))

    def text(words: list[bytes]):
        ends = np.zeros(len(words) + 1, dtype=np.int32)
        np.cumsum([len(w) for w in words], out=ends[1:])
        return pa.Array.from_buffers(
            pa.string(), len(words), [None, pa.py_buffer(ends), pa.py_buffer(b"".join(words))]
        )

    n = len(ok)
    arrays = {"point": pa.Array.from_buffers(pa.int64(), n, [None, pa.py_buffer(np.arange(n))])}
    arrays["status"] = text([b"ok" if o else b"failed" for o in ok])
    arrays["reason"] = text([b"" if o else b"outside the limits" for o in ok])
    arrays["method"] = text([b"newton"] * n)
    for name, v in cols.items():
        if v.dtype == bool:
            arrays[name] = pa.Array.from_buffers(
                pa.bool_(), n, [bits(ok), bits(v)], null_count=n - int(ok.sum())
            )
        else:
            v = np.ascontiguousarray(v, dtype=np.float64)
            good = np.isfinite(v)
            nulls = n - int(good.sum())
            arrays[name] = pa.Array.from_buffers(
                pa.float64(), n, [bits(good) if nulls else None, pa.py_buffer(v)], null_count=nulls
            )
    return arrays


def floor_once(nv: int, nh: int, out: str) -> None:
    """The bare floor of a study process, on the same path as symflight: the deck's numbers
    read with PyYAML into the A310 equations written directly in CasADi; the Newton step and
    the exact A, B as C (CasADi's code generator and the C compiler, cached as symflight
    caches its own; CasADi's VM under ``SYMFLIGHT_NATIVE=off``), each mapped over blocks of
    the grid through zero-copy buffers; limits; batched eigenvalues and each eigenvalue's
    figures; one Parquet file of the same shape as the study's table (95 columns: 1 int64,
    3 strings, 85 float64, 6 bool, NaN as null) built from Arrow buffers — no validation,
    labelling, outputs, progress, chunk files, summary or fsync."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    step, lin = floor_functions()
    V, H = np.meshgrid(np.linspace(100, 300, nv), np.linspace(0, 10000, nh), indexing="ij")
    C = np.stack([V.ravel(), H.ravel()], axis=1)
    Z, res, AB = floor_solve(step, lin, C)
    n = len(C)
    ok = (
        (res <= 1e-10)
        & (Z >= FLOOR_LIMITS[0] - 1e-9).all(axis=1)
        & (Z <= FLOOR_LIMITS[1] + 1e-9).all(axis=1)
    )
    eig = np.full((n, 5), np.nan, dtype=complex)
    eig[ok] = np.linalg.eigvals(AB[ok, :25].reshape(-1, 5, 5))
    zs = np.where(ok[:, None], Z, np.nan)
    cols = {"V": C[:, 0], "H": C[:, 1], "gamma": np.zeros(n), "residual": res}
    cols |= dict(zip(("alpha", "throttle", "elevator"), zs.T, strict=True))
    cols |= {
        f"needs.{k}": np.where(ok, np.nan, Z[:, i])
        for i, k in enumerate(("alpha", "throttle", "elevator"))
    }
    cols |= {f"A[{i // 5},{i % 5}]": AB[:, i] for i in range(25)}
    cols |= {f"B[{i // 2},{i % 2}]": AB[:, 25 + i] for i in range(10)}
    for k in range(5):
        cols[f"eig{k + 1}.re"], cols[f"eig{k + 1}.im"] = eig[:, k].real, eig[:, k].imag
    cols |= floor_figures(eig)
    for k in range(3):
        cols[f"eig{k + 1}.stable"] = eig[:, k].real < 0
        cols[f"eig{k + 1}.oscillatory"] = eig[:, k].imag != 0
    table = pa.Table.from_pydict(floor_arrays(cols, ok))
    pq.write_table(table, out, use_dictionary=["status", "reason", "method"])


#: what the floor is compared with: the study's trim and modes (the floor labels nothing)
FLOOR_OUTPUTS = "trim, modes"


def floor_cmd(nv: int, nh: int, out: Path) -> list[str]:
    """The floor as its own process: ``python -m bench_study --floor-once`` (``-m``: from
    its cached byte code, as symflight's modules are; this file's harness not imported)."""
    return [sys.executable, "-m", "bench_study", "--floor-once", str(nv), str(nh), str(out)]


def paired(a: list[str], b: list[str], repeat: int, env: dict[str, str]) -> list[tuple]:
    """``a`` and ``b`` run in turns (a b a b …) ``repeat`` times after one of each untimed:
    each pair's (wall a, wall b, CPU a, CPU b) — CPU: user + system of the process and the
    children it waited for (its worker processes)."""
    run_env = {**os.environ, **env}

    def once(cmd: list[str]) -> tuple[float, float]:
        t = time.perf_counter()
        proc = subprocess.Popen(
            cmd, cwd=ROOT, env=run_env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t
        if os.waitstatus_to_exitcode(status):
            raise SystemExit(f"{' '.join(cmd)} failed")
        return wall, usage.ru_utime + usage.ru_stime

    once(a), once(b)
    pairs = []
    for _ in range(repeat):
        (wa, ca_), (wb, cb) = once(a), once(b)
        pairs.append((wa, wb, ca_, cb))
    return pairs


def floor_ratios(tmp: Path, repeat: int) -> None:
    """Whole ``symflight study`` processes (A310, trim + modes) against the floor
    (:func:`floor_once`) on the same path, at 10 000 and 100 000 points, natively and in
    CasADi's VM: medians of the wall and CPU seconds, and the median of the pairs' ratios."""
    import importlib.util
    import statistics

    pandas = importlib.util.find_spec("pandas") is not None
    print(
        f"whole processes against the floor (A310, outputs {FLOOR_OUTPUTS}; pandas "
        f"{'installed' if pandas else 'not installed'} in this venv; median of "
        f"{max(3, repeat)} pairs run in turns):"
    )
    print(
        "    points  path       study s (CPU s)   floor s (CPU s)   ratio wall  CPU"
        "  (target <= 1.5x)"
    )
    for nv, nh in ((NV, NH), (NV, 10 * NH)):
        study = write_study(tmp, nv, nh, FLOOR_OUTPUTS)
        for path, env in (("native C", {}), ("CasADi VM", {"SYMFLIGHT_NATIVE": "off"})):
            a = symflight_cmd() + ["study", str(study), "--out", str(tmp / f"floor-{nh}")]
            b = floor_cmd(nv, nh, tmp / "floor.parquet")
            runs = paired(a, b, max(3, repeat), env)
            med = [statistics.median(r[k] for r in runs) for k in range(4)]
            wall = statistics.median(r[0] / r[1] for r in runs)
            cpu = statistics.median(r[2] / r[3] for r in runs)
            print(
                f"  {nv * nh:>8,}  {path:9s}  {med[0]:6.2f} ({med[2]:5.2f})    "
                f"{med[1]:6.2f} ({med[3]:5.2f})      {wall:4.2f}x  {cpu:4.2f}x",
                flush=True,
            )


def write_study(folder: Path, nv: int, nh: int, outputs: str = FULL) -> Path:
    path = folder / f"bench_{nv}x{nh}_{len(outputs.split(','))}.yaml"
    path.write_text(STUDY.format(deck=DECK, nv=nv, nh=nh, outputs=outputs))
    return path


def timed(
    cmd: list[str],
    cwd: Path,
    repeat: int,
    env: dict[str, str] | None = None,
    fresh_cache: Path | None = None,
) -> float:
    """Best wall time of ``cmd``; with ``fresh_cache`` every run starts from an empty
    native-code cache there (so it compiles)."""
    best = math.inf
    for k in range(repeat):
        run_env = {**os.environ, **(env or {})}
        if fresh_cache is not None:
            run_env["SYMFLIGHT_CACHE_DIR"] = str(fresh_cache / str(k))
        t = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, cwd=cwd, env=run_env)
        best = min(best, time.perf_counter() - t)
    return best


def symflight_cmd() -> list[str]:
    exe = Path(sys.executable).with_name("symflight")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "symflight"]


def bare_newton(model, cond: np.ndarray, params: np.ndarray):
    """The practical limit: CasADi map of the residual and its Jacobian, numpy Newton steps."""
    import casadi as ca

    z = ca.SX.sym("z", 3)
    c = ca.SX.sym("c", 3)
    p = ca.SX.sym("p", len(model.param_names))
    x = ca.vertcat(c[0], c[2], 0, z[0], c[1], 0)
    u = ca.vertcat(z[1], z[2])
    r = model.residual(x, u, p)
    fn = ca.Function("rj", [z, c, p], [r, ca.densify(ca.vec(ca.jacobian(r, z).T))])
    n = len(cond)
    buf, trigger = fn.map(n).buffer()
    Z = np.tile([0.05, 0.5, 0.0], (n, 1))
    R, J = np.empty((n, 3)), np.empty((n, 9))
    for i, a in enumerate((Z, cond, params)):
        buf.set_arg(i, memoryview(a))
    buf.set_res(0, memoryview(R))
    buf.set_res(1, memoryview(J))

    keep = (cond, params, buf)  # the buffer points into these arrays: keep them (and it) alive

    def run() -> np.ndarray:
        assert keep
        Z[:] = [0.05, 0.5, 0.0]
        for _ in range(30):
            trigger()
            if np.nanmax(np.abs(R)) <= 1e-13:
                break
            Z[:] -= np.linalg.solve(J.reshape(n, 3, 3), R[..., None])[..., 0]
        return Z

    return run


SIX_DOF_STUDY = """aircraft: {deck}
model: six_dof
grid:
  V: {{from: 120, to: 270, num: {nv}}}
  H: {{from: 0, to: 10000, num: {nh}}}
outputs: [{outputs}]
"""


def bare_newton_trim(model, problem, cond: np.ndarray, params: np.ndarray):
    """The floor of a study: the trim's own residual (symflight's compiled ``TrimSpec`` r(z; c,
    p), e.g. the 6-DOF wings-level one) and its Jacobian in one mapped Function, numpy Newton
    steps from a fixed start; then A, B mapped and batched eigenvalues — no deck, limits,
    labelling or Levels."""
    import casadi as ca

    z, c, p = problem.z, problem.c, problem.p
    r = problem.r
    n_z = r.shape[0]
    fn = ca.Function("rj", [z, c, p], [r, ca.densify(ca.vec(ca.jacobian(r, z).T))])
    A_, B_ = model.jacobians(problem.x, problem.u, p)  # (the model's exact Jacobians)
    jac = ca.Function("ab", [z, c, p], [ca.densify(A_), ca.densify(B_)])
    n, n_x = len(cond), A_.shape[0]
    rj, ab = fn.map(n), jac.map(n)
    guess = problem.guess.map(n) if problem.guess is not None else None
    start = np.array([k.guess for k in problem.spec.unknowns])

    def run() -> np.ndarray:
        # from the equations' own estimate where the trim has one (as symflight starts)
        Z = np.asarray(guess(cond.T, params.T)).T if guess else np.tile(start, (n, 1))
        for _ in range(30):
            R, J = (np.asarray(v).T for v in rj(Z.T, cond.T, params.T))
            if np.nanmax(np.abs(R)) <= 1e-13:
                break
            Z -= np.linalg.solve(J.reshape(n, n_z, n_z), R[..., None])[..., 0]
        A = np.asarray(ab(Z.T, cond.T, params.T)[0]).reshape(n_x, n, n_x).transpose(1, 0, 2)
        return np.linalg.eigvals(A)

    return run


def in_process_six_dof(tmp: Path, repeat: int, deck: str = DECK) -> None:
    """A 10 000-point 6-DOF study's computation against :func:`bare_newton_trim`."""
    from symflight.study import load_study
    from symflight.study.compute import compute_points, context

    path = tmp / "six_dof.yaml"
    path.write_text(SIX_DOF_STUDY.format(deck=deck, nv=NV, nh=NH, outputs=TARGET))
    plan = load_study(path)
    ctx = context(plan)

    def target() -> None:
        for k in range(plan.n_chunks):
            compute_points(ctx, *plan.chunk_range(k))

    pts = plan.points(0, plan.n_points, ctx.model.param_names, ctx.model.param_values)
    bare = bare_newton_trim(
        ctx.model,
        ctx.model.trim_problem(plan.trim),
        np.ascontiguousarray(pts["condition"]),
        np.ascontiguousarray(pts["params"]),
    )
    for fn in (target, bare):
        fn()
    rounds = max(5, repeat)
    t_target, t_bare = best_of([target, bare], rounds)
    how = "native C" if ctx.solver.native else "CasADi VM"
    print(
        f"6-DOF {ctx.model.deck.name}, in process (no files), {plan.n_points} points, "
        f"best of {rounds} in turns:"
    )
    print(f"  bare CasADi map + Newton + A/B + eigenvalues (CasADi VM)   {1e3 * t_bare:7.1f} ms")
    print(
        f"  study computation: trim + A/B + modes + Levels ({how:8s}) "
        f"{1e3 * t_target:7.1f} ms   ratio {t_target / t_bare:4.2f}x (target <= 2x)"
    )


def best_of(fns, repeat: int) -> list[float]:
    """Best time of each function over ``repeat`` rounds, the functions run in turns."""
    best = [math.inf] * len(fns)
    for _ in range(repeat):
        for k, fn in enumerate(fns):
            t = time.perf_counter()
            fn()
            best[k] = min(best[k], time.perf_counter() - t)
    return best


def in_process(tmp: Path, repeat: int) -> None:
    """The study's computation (no files) against the bare CasADi map + Newton loop."""
    import dataclasses

    from symflight.study import load_study
    from symflight.study.batch import BatchSolver
    from symflight.study.compute import compute_points, context

    def study_fn(outputs: str, native: bool = True):
        plan = load_study(write_study(tmp, NV, NH, outputs))
        ctx = context(plan)
        if not native:  # the same computation in CasADi's virtual machine
            ctx = dataclasses.replace(ctx, solver=BatchSolver(ctx.model, plan.states, plan.inputs))

        def run() -> None:
            for k in range(plan.n_chunks):
                compute_points(ctx, *plan.chunk_range(k))

        return plan, ctx, run

    plan, ctx, target = study_fn(TARGET)
    _, _, target_vm = study_fn(TARGET, native=False)
    _, _, full = study_fn(FULL)
    pts = plan.points(0, plan.n_points, ctx.model.param_names, ctx.model.param_values)
    bare = bare_newton(
        ctx.model, np.ascontiguousarray(pts["condition"]), np.ascontiguousarray(pts["params"])
    )
    from symflight.analysis import spectrum

    def one_thread() -> None:  # the eigen-analysis not split across the cores
        saved, spectrum.THREAD_MIN = spectrum.THREAD_MIN, 1 << 62
        try:
            target()
        finally:
            spectrum.THREAD_MIN = saved

    fns = [target, one_thread, target_vm, full, bare]
    for fn in fns:
        fn()
    rounds = max(10, repeat)
    t_target, t_one, t_vm, t_full, t_bare = best_of(fns, rounds)
    how = "native C" if ctx.solver.native else "CasADi VM (no C compiler?)"
    print(f"in process (no files), {plan.n_points} points, best of {rounds} in turns:")
    print(f"  bare CasADi map + Newton loop (trim only, CasADi VM)       {1e3 * t_bare:7.1f} ms")
    print(
        f"  study computation: trim + A/B + modes + Levels ({how:8s}) "
        f"{1e3 * t_target:7.1f} ms   ratio {t_target / t_bare:4.2f}x (target <= 2x)"
    )
    print(
        f"    the same on one core (eigenvalues not split in 2 threads) "
        f"{1e3 * t_one:7.1f} ms   ratio {t_one / t_bare:4.2f}x"
    )
    print(
        f"    the same in CasADi's VM (SYMFLIGHT_NATIVE=off)           "
        f"{1e3 * t_vm:7.1f} ms   ratio {t_vm / t_bare:4.2f}x"
    )
    print(
        f"  full outputs: trim + A/B + modes + approximations + Levels "
        f"{1e3 * t_full:7.1f} ms   ratio {t_full / t_bare:4.2f}x (for information)"
    )


def peak_memory(cmd: list[str], cwd: Path) -> tuple[float, float]:
    """Wall time and the peak resident memory (MB) of a process and its children."""
    t, mb, _ = peak_memory_cpu(cmd, cwd)
    return t, mb


def peak_memory_cpu(cmd: list[str], cwd: Path) -> tuple[float, float, float]:
    """Wall time, peak resident memory (MB) and CPU time (user + system, s) of a process
    and its children (the CPU time shows linear cost even on a machine shared with others,
    where the wall time depends on how much of the cores the run gets)."""

    def tree_rss(pid: int) -> int:
        total, todo = 0, [pid]
        while todo:
            p = todo.pop()
            try:
                with open(f"/proc/{p}/statm") as f:
                    total += int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
                with open(f"/proc/{p}/task/{p}/children") as f:
                    todo += [int(c) for c in f.read().split()]
            except OSError:
                pass
        return total

    t = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    peak = 0
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        peak = max(peak, tree_rss(proc.pid))
        time.sleep(0.02)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode:
        raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode})")
    return time.perf_counter() - t, peak / 2**20, usage.ru_utime + usage.ru_stime


#: --scaling: grid sizes (V × H points) and whether the floor runs beside (it holds the
#: whole grid in memory, so not at 10⁷)
SCALING = ((100, 100, True), (100, 1000, True), (1000, 1000, True))
TEN_MILLION = (1000, 10000, False)


def scaling(tmp: Path, ten_million: bool) -> None:
    """Whole study processes from 10⁴ points up: cost per point and peak memory, each
    beside the 10⁴ run's and the bare floor's of the same size."""
    sizes = SCALING + ((TEN_MILLION,) if ten_million else ())
    study = symflight_cmd() + ["study"]
    warm = write_study(tmp, 100, 100, TARGET)
    subprocess.run([*study, str(warm), "--out", str(tmp / "warm")], check=True, capture_output=True)
    print("scaling: whole processes, trim + modes + Levels, chunks of 10 000 points streamed")
    print(
        "  (marginal: µs per point added since the size before, and its ratio to the step "
        "before's; linear cost keeps it flat)"
    )
    print(
        "      points  study s  µs/pt  marginal (ratio)  peak MB (vs 1e4)  CPU µs/pt (vs 1e4)"
        "   floor s    MB  ratio"
    )
    base: tuple[float, float] | None = None
    last: tuple[int, float, float] | None = None  # points, seconds, marginal µs/point
    for nv, nh, with_floor in sizes:
        n = nv * nh
        path = write_study(tmp, nv, nh, TARGET)
        t, mb, cpu = peak_memory_cpu([*study, str(path), "--out", str(tmp / f"scale{n}")], ROOT)
        per = t / n
        base = base or (cpu / n, mb)
        marginal, vs = "", ""
        if last is not None:
            m = 1e6 * (t - last[1]) / (n - last[0])
            marginal = f"{m:6.2f}"
            vs = f"({m / last[2]:4.2f}x)" if last[2] else ""
            last = (n, t, m)
        else:
            last = (n, t, 0.0)
        line = (
            f"  {n:>10,}  {t:7.2f}  {1e6 * per:5.2f}  {marginal:>8} {vs:>8}"
            f"  {mb:7.0f} ({mb / base[1]:4.2f}x)  {1e6 * cpu / n:9.2f} ({cpu / n / base[0]:4.2f}x)"
        )
        if with_floor:
            tf, mbf = peak_memory(floor_cmd(nv, nh, tmp / "floor.parquet"), ROOT)
            line += f"   {tf:7.2f} {mbf:5.0f}  {t / tf:4.2f}x"
        print(line, flush=True)
        if n == 1_000_000:
            out = str(tmp / "scale-one")
            t1, mb1 = peak_memory([*study, str(path), "--out", out, "--workers", "1"], ROOT)
            print(
                f"  {n:>10,}  {t1:8.2f}  with --workers 1 ({mb1:.0f} MB): the default "
                f"({os.cpu_count()} cores) is {t1 / t:4.2f}x faster",
                flush=True,
            )
        for old in tmp.glob("scale*"):
            subprocess.run(["rm", "-rf", str(old)], check=False)


# ------------------------------------------------------------------ --phases
def phases(tmp: Path, nh: int = 10 * NH) -> None:
    """CPU milliseconds (all threads, ``time.process_time``) of each phase of each 10 000-point
    chunk of the A310 study (trim + modes), in this process, and their median and mean
    over the chunks: what a study does per chunk beyond the floor's Newton, A/B and
    eigenvalues (the first chunk's also hold first-call costs, e.g. pyarrow's IPC)."""
    import io
    import statistics
    from typing import Any

    import symflight.analysis.modal as modal
    import symflight.study.batch as batch
    import symflight.study.compute as compute
    from symflight.study import load_study
    from symflight.study.runner import Summary, validity_words
    from symflight.study.storage import Store, parquet_writer

    ms: dict[str, float] = {}

    def timed_call(owner: Any, name: str, label: str) -> None:
        f = getattr(owner, name)

        def g(*a: Any, **k: Any) -> Any:
            t = time.process_time()
            try:
                return f(*a, **k)
            finally:
                ms[label] = ms.get(label, 0.0) + 1e3 * (time.process_time() - t)

        setattr(owner, name, g)

    timed_call(batch, "limit_reasons", "  of which reasons (limit_reasons)")
    timed_call(batch.BatchSolver, "trim", "trim (Newton, continuation, reasons)")
    timed_call(batch.BatchSolver, "linear", "A, B, outputs")
    timed_call(modal, "eigen_participation", "  of which eigenvalues")
    timed_call(compute, "batch_modes", "modes (eigenvalues, labels, figures)")
    timed_call(compute, "_warning_columns", "validity")
    plan = load_study(write_study(tmp, NV, nh, FLOOR_OUTPUTS))
    ctx = compute.context(plan)
    store = Store(tmp / "phases", ctx.units, {"study": "phases"})
    summary = Summary("phases", "", shown=dict.fromkeys(plan.unknowns, 1.0))
    summary.checks = validity_words(ctx.model)
    rows: dict[str, list[float]] = {}
    writer = None

    def clock(label: str, step: Any, *args: Any) -> Any:
        t = time.process_time()
        out = step(*args)
        ms[label] = 1e3 * (time.process_time() - t)
        return out

    for k in range(plan.n_chunks):
        ms.clear()
        cols = clock("compute, all of it", compute.compute_points, ctx, *plan.chunk_range(k))
        inner = sum(v for key, v in ms.items() if not key.startswith((" ", "compute")))
        ms["  of which columns (the rest)"] = ms["compute, all of it"] - inner
        clock("Arrow table", store.table, cols)
        table = clock("chunk file (with its table)", store.write_chunk, k, cols)
        writer = writer or parquet_writer(io.BytesIO(), table.schema)
        clock("Parquet", writer.write_table, table)
        clock("summary", summary.consume, table)
        for key, v in ms.items():
            rows.setdefault(key, [0.0] * k).append(v)
        for v in rows.values():  # (a phase a chunk did not reach: 0 ms)
            v.extend([0.0] * (k + 1 - len(v)))
    print(f"CPU ms per chunk of 10 000 points ({plan.n_points:,} points, {plan.n_chunks} chunks):")
    for key, v in rows.items():
        print(
            f"  {key:40s} median {statistics.median(v):6.1f}  mean {statistics.mean(v):6.1f}"
            f"  ({' '.join(f'{x:.0f}' for x in v)})"
        )


# ------------------------------------------------------------------ main
def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3, help="best of N for each timing")
    ap.add_argument("--million", action="store_true", help="also run 1e6 points (about 1 min)")
    ap.add_argument("--in-process", action="store_true", help="only the in-process figures")
    ap.add_argument(
        "--six-dof", action="store_true", help="only the 6-DOF in-process figures (10 000 points)"
    )
    ap.add_argument(
        "--deck", default=str(DECK), help="the deck of --six-dof (e.g. aircraft/f16.yaml)"
    )
    ap.add_argument(
        "--scaling", action="store_true", help="only the scaling figures: 1e4, 1e5, 1e6 points"
    )
    ap.add_argument(
        "--ten-million", action="store_true", help="--scaling up to 1e7 points (a few minutes)"
    )
    ap.add_argument(
        "--floor",
        action="store_true",
        help="only the whole-process ratios against the floor (1e4 and 1e5 points, native and VM)",
    )
    ap.add_argument(
        "--phases",
        action="store_true",
        help="only the CPU ms of each phase of each chunk of the 100 000-point study",
    )
    ap.add_argument("--plain-loop", metavar="OUT", help=argparse.SUPPRESS)
    ap.add_argument("--floor-once", nargs=3, metavar=("NV", "NH", "OUT"), help=argparse.SUPPRESS)
    ap.add_argument("--warm", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.plain_loop:
        plain_loop(args.plain_loop, args.warm)
        return
    print(f"cores: {os.cpu_count()}")
    # the floor runs as ``python -m bench_study`` (floor_cmd): this folder on the path
    scripts = os.path.dirname(os.path.abspath(__file__))
    os.environ["PYTHONPATH"] = os.pathsep.join(
        filter(None, [scripts, os.environ.get("PYTHONPATH")])
    )
    # symflight's byte code compiled once, as 'pip install' does (an editable install
    # under PYTHONDONTWRITEBYTECODE would compile every module in every process)
    subprocess.run(
        [sys.executable, "-m", "compileall", "-q", os.path.join(ROOT, "src", "symflight")],
        check=False,
        capture_output=True,
    )
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        # the compiled study Functions of this run (and its subprocesses) stay in tmp
        os.environ["SYMFLIGHT_CACHE_DIR"] = str(tmp / "cache")
        if args.in_process:
            in_process(tmp, args.repeat)
            return
        if args.six_dof:
            in_process_six_dof(tmp, args.repeat, Path(args.deck).resolve())
            return
        if args.scaling or args.ten_million:
            scaling(tmp, args.ten_million)
            return
        if args.floor:
            floor_ratios(tmp, args.repeat)
            return
        if args.phases:
            phases(tmp)
            return
        study = write_study(tmp, NV, NH)
        out_np = tmp / "plain.npy"
        t_plain = timed([sys.executable, __file__, "--plain-loop", str(out_np)], ROOT, 1)
        t_warm = timed(
            [sys.executable, __file__, "--plain-loop", str(tmp / "w.npy"), "--warm"], ROOT, 1
        )
        cmd = symflight_cmd() + ["study", str(study), "--out", str(tmp / "out")]
        t_first = timed(cmd, ROOT, args.repeat, fresh_cache=tmp / "cold-cache")
        timed(cmd, ROOT, 1)  # compiles into this run's cache (not timed) ...
        t_study = timed(cmd, ROOT, args.repeat)  # ... which these runs load
        t_vm = timed(cmd, ROOT, args.repeat, env={"SYMFLIGHT_NATIVE": "off"})
        import pyarrow.parquet as pq

        table = pq.read_table(tmp / "out" / "results.parquet", columns=["short_period.wn"])
        wn = np.array(table.column(0).to_numpy(zero_copy_only=False), float).reshape(NV, NH)
        plain = np.load(out_np)
        both = np.isfinite(wn) & np.isfinite(plain)
        only_one = int(np.sum(np.isfinite(wn) != np.isfinite(plain)))
        print(f"{NV * NH} points, whole processes from a cold shell:")
        print(f"  plain fsolve + central differences loop   {t_plain:8.2f} s")
        print(f"    the same, warm-started from the last point{t_warm:8.2f} s")
        print(
            f"  symflight study                           {t_study:8.2f} s"
            f"   ratio {t_plain / t_study:5.1f}x (target >= 20x)"
        )
        print(
            f"    first run (compiles the native code)    {t_first:8.2f} s"
            f"   ratio {t_plain / t_first:5.1f}x"
        )
        print(
            f"    CasADi VM (SYMFLIGHT_NATIVE=off)        {t_vm:8.2f} s"
            f"   ratio {t_plain / t_vm:5.1f}x"
        )
        dev = np.max(np.abs(wn[both] - plain[both]) / wn[both])
        print(
            f"  trimmed by both {int(both.sum())}, by one only {only_one} (fsolve failures or"
            f" limits at rounding); max |Δω_n|/ω_n {dev:.1e}"
        )

        floor_ratios(tmp, args.repeat)
        in_process(tmp, args.repeat)
        if args.million:
            big = write_study(tmp, 1000, 1000)
            t_big, mb = peak_memory(
                symflight_cmd() + ["study", str(big), "--out", str(tmp / "big")], ROOT
            )
            t_floor, mb_floor = peak_memory(floor_cmd(1000, 1000, tmp / "floor.parquet"), ROOT)
            print(
                f"1 000 000 points: {t_big:.1f} s, peak memory of the process tree "
                f"{mb:.0f} MB (target < 2048 MB); bare floor {t_floor:.1f} s, {mb_floor:.0f} MB:"
                f" ratio {t_big / t_floor:4.2f}x"
            )


if __name__ == "__main__":
    if sys.argv[1:2] == ["--floor-once"]:  # (before argparse: a floor imports only its own)
        floor_once(int(sys.argv[2]), int(sys.argv[3]), sys.argv[4])
    else:
        main()
