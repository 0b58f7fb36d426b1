#!/usr/bin/env python3
"""Benchmark: symflight against JSBSim's own trim and linearization, on an imported aircraft.

In one process, at the same condition (default: the 737 at 30 000 ft geometric, Mach 0.78,
level, wings level, gear and flaps up):

* JSBSim 1.3.3 on the aircraft's original XML (its FCS, yaw damper and rotating WGS84
  Earth included, as its users run it): ``run_ic`` + ``do_trim(1)`` (FGTrim's full trim)
  and ``FGLinearization`` (central differences, 12 states);
* symflight on the imported deck ``aircraft/jsbsim/<aircraft>.yaml``: ``trim`` +
  ``linearize`` + ``modes`` (the model built once, as a session or a study does).

Both are timed in turn in the same loop (so a busy spell of a shared machine slows both
alike) and the medians printed side by side with their ratio.  Every JSBSim trim starts
from the same initial state (α = β = 0, the throttle and elevator commands at 0): FGTrim
leaves its solution in the initial condition, and a trim started there is twice as fast.
JSBSim's trim is looser than symflight's (it stops at ~1e-4 ft/s²): the residual
accelerations of both are printed, and the two trims side by side (they differ by
JSBSim's planet: its local gravity, the Earth's rotation and curvature; symflight flies
flat and non-rotating with the standard g).  Then a cold ``symflight linearize`` of the
imported deck (a new process each run, what a user's shell sees: bytecode compiled, so
PYTHONDONTWRITEBYTECODE is unset for it) is timed the same way; target under 1 s.

Run: ``python scripts/bench_jsbsim.py [--aircraft 737] [--repeat 20]`` (needs ``jsbsim``).
"""

from __future__ import annotations

import argparse
import compileall
import contextlib
import math
import os
import shutil
import statistics
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FT = 0.3048


@contextlib.contextmanager
def quiet_fds():
    """JSBSim's C++ prints (its banner; "Could not bind to TCP input socket" when another
    process holds the 737's input port) silenced at the file descriptors, around the
    untimed calls only."""
    sys.stdout.flush()
    saved = [os.dup(1), os.dup(2)]
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        os.dup2(null, 2)
        yield
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, null):
            os.close(fd)


class JSBSimCase:
    """A loaded JSBSim aircraft and the condition to trim it at, reset before every trim."""

    def __init__(self, aircraft: str, h_ft: float, mach: float) -> None:
        import jsbsim

        self.jsbsim = jsbsim
        with quiet_fds():
            self.fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
            self.fdm.set_debug_level(0)
            self.fdm.load_model(aircraft)
        self.engines = self.fdm.get_propulsion().get_num_engines()
        self.h_ft, self.mach = h_ft, mach
        self.failures = 0

    def reset(self) -> None:
        """The same initial state every time: gear up (JSBSim's default is down), the
        trim's unknowns at 0, then the altitude and the speed."""
        fdm = self.fdm
        fdm["gear/gear-cmd-norm"] = 0.0
        fdm["gear/gear-pos-norm"] = 0.0
        fdm["fcs/elevator-cmd-norm"] = 0.0
        for i in range(self.engines):
            fdm[f"fcs/throttle-cmd-norm[{i}]"] = 0.0
        fdm["ic/h-sl-ft"] = self.h_ft
        fdm["ic/alpha-deg"] = 0.0
        fdm["ic/beta-deg"] = 0.0
        fdm["ic/mach"] = self.mach
        fdm["ic/gamma-deg"] = 0.0
        fdm["ic/phi-deg"] = 0.0
        with quiet_fds():
            fdm.run_ic()

    def trim(self) -> float:
        """``do_trim(1)`` from the reset state: its wall time (a failure is counted)."""
        self.reset()
        t0 = time.perf_counter()
        try:
            self.fdm.do_trim(1)
        except self.jsbsim.TrimFailureError:
            self.failures += 1
        return time.perf_counter() - t0

    def linearize(self) -> tuple[float, object]:
        """``FGLinearization`` at the current (trimmed) state: wall time and the result."""
        t0 = time.perf_counter()
        lin = self.jsbsim.FGLinearization(self.fdm)
        return time.perf_counter() - t0, lin

    def state(self) -> dict[str, float]:
        fdm = self.fdm
        acc = [abs(fdm[f"accelerations/{a}dot-ft_sec2"]) for a in "uvw"]
        return {
            "alpha": fdm["aero/alpha-rad"],
            "elevator": fdm["fcs/elevator-pos-rad"],
            "throttle": fdm["fcs/throttle-pos-norm[0]"],
            "acceleration": max(acc),
            "gravity": fdm["accelerations/gravity-ft_sec2"] * FT,
        }


def symflight_once(sf, model, h_m: float, mach: float) -> tuple[float, float, object, list]:
    """One trim + linearize + modes: its wall time, the trim's alone, the trim, the modes."""
    t0 = time.perf_counter()
    op = sf.trim(model, Mach=mach, H=h_m)
    t1 = time.perf_counter()
    modes = sf.modes(sf.linearize(op))
    return time.perf_counter() - t0, t1 - t0, op, modes


def cold(deck: str, h_ft: float, mach: float, repeat: int) -> list[float]:
    """Wall times of ``symflight linearize DECK`` in a new process each (one warm-up run
    first, so that every module's bytecode is on disk, as in a user's install)."""
    import symflight

    for folder in (os.path.dirname(symflight.__file__), os.path.join(ROOT, "scripts")):
        compileall.compile_dir(folder, quiet=1)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    exe = shutil.which("symflight", path=os.path.dirname(sys.executable))
    command = [exe] if exe else [sys.executable, "-m", "symflight"]
    command += ["linearize", deck, "-c", f"Mach={mach}", "-c", f"H={h_ft:g}ft"]
    out = []
    for k in range(repeat + 1):
        t0 = time.perf_counter()
        subprocess.run(command, check=True, env=env, capture_output=True, cwd=ROOT)
        if k:
            out.append(time.perf_counter() - t0)
    return out


def _oscillatory(eigenvalues: np.ndarray) -> str:
    pairs = sorted((z for z in eigenvalues if z.imag > 1e-3), key=lambda z: -abs(z))
    return ", ".join(f"{z.real:.4f}±{z.imag:.4f}j" for z in pairs)


def report(args, jsb: JSBSimCase, times: dict[str, list[float]], ours: tuple, lin) -> None:
    """Print the medians, the ratio and the two trims side by side."""
    trim_ms, lin_ms, sf_ms, sf_trim_ms = (
        1e3 * statistics.median(times[k]) for k in ("trim", "lin", "sf", "sf_trim")
    )
    total = trim_ms + lin_ms
    op, modes = ours
    mine = model_state(op)
    theirs = jsb.state()
    print(
        f"{args.aircraft} at {args.h_ft:g} ft, Mach {args.mach}, level; medians of "
        f"{args.repeat} (machine: {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f})"
    )
    print(f"  JSBSim do_trim(1)                {trim_ms:10.2f} ms   ({jsb.failures} failed)")
    print(f"  JSBSim FGLinearization           {lin_ms:10.2f} ms")
    print(f"  JSBSim trim + linearization      {total:10.2f} ms")
    print(f"  symflight trim+linearize+modes   {sf_ms:10.2f} ms   (trim alone {sf_trim_ms:.2f} ms)")
    print(f"  ratio JSBSim / symflight         {total / sf_ms:10.1f} x")
    print(f"{'':39}{'JSBSim':>14}{'symflight':>14}")
    for name, unit, scale in (("alpha", "deg", 180 / math.pi), ("elevator", "deg", 180 / math.pi)):
        print(f"  {name:<37}{theirs[name] * scale:14.6f}{mine[name] * scale:14.6f}  {unit}")
    print(f"  {'throttle':<37}{theirs['throttle']:14.6f}{mine['throttle']:14.6f}")
    print(
        f"  {'trim residual max|du,dv,dw/dt| ft/s²':<37}{theirs['acceleration']:14.2e}"
        f"{mine['acceleration']:14.2e}"
    )
    print(f"  {'gravity (m/s²)':<37}{theirs['gravity']:14.6f}{mine['gravity']:14.6f}")
    print(f"  oscillatory roots, JSBSim (FCS on):   {_oscillatory(np.linalg.eigvals(lin))}")
    roots = np.concatenate([m.eigenvalues for m in modes])
    print(f"  oscillatory roots, symflight (bare):  {_oscillatory(roots)}")


def model_state(op) -> dict[str, float]:
    """The trim's α, elevator, throttle and its largest body acceleration (ft/s²)."""
    model = op.model
    xdot = model.xdot(op.x, op.u)
    names = list(model.state_names)
    v, alpha, beta = (op.states[n] for n in ("V", "alpha", "beta"))
    # body velocity (u, v, w) from (V, α, β), and its rate from (V̇, α̇, β̇)
    vdot, adot, bdot = (xdot[names.index(n)] for n in ("V", "alpha", "beta"))
    jac = np.array(
        [
            [math.cos(alpha) * math.cos(beta), -v * math.sin(alpha) * math.cos(beta), 0.0],
            [math.sin(beta), 0.0, v * math.cos(beta)],
            [math.sin(alpha) * math.cos(beta), v * math.cos(alpha) * math.cos(beta), 0.0],
        ]
    )
    acc = np.abs(jac @ np.array([vdot, adot, bdot])) / FT
    return {
        "alpha": alpha,
        "elevator": op.controls["elevator"],
        "throttle": op.controls["throttle"],
        "acceleration": float(acc.max()),
        "gravity": 9.80665,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aircraft", default="737")
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--cold-repeat", type=int, default=5)
    ap.add_argument("--h-ft", type=float, default=30000.0)
    ap.add_argument("--mach", type=float, default=0.78)
    args = ap.parse_args()
    import symflight as sf

    deck = os.path.join(ROOT, "aircraft", "jsbsim", f"{args.aircraft}.yaml")
    jsb = JSBSimCase(args.aircraft, args.h_ft, args.mach)
    h_m = args.h_ft * FT
    t0 = time.perf_counter()
    model = sf.build_model(sf.load_deck(deck))
    symflight_once(sf, model, h_m, args.mach)
    build = time.perf_counter() - t0
    jsb.trim()  # warm
    jsb.linearize()
    times: dict[str, list[float]] = {"trim": [], "lin": [], "sf": [], "sf_trim": []}
    for _ in range(args.repeat):
        times["trim"].append(jsb.trim())
        spent, lin = jsb.linearize()
        times["lin"].append(spent)
        spent, spent_trim, op, modes = symflight_once(sf, model, h_m, args.mach)
        times["sf"].append(spent)
        times["sf_trim"].append(spent_trim)
    jsb.trim()  # the trimmed state, for the side-by-side
    report(args, jsb, times, (op, modes), lin.system_matrix)
    print(f"  symflight load + build + first call {build:7.2f} s")
    runs = cold(deck, args.h_ft, args.mach, args.cold_repeat)
    print(
        f"  cold `symflight linearize {os.path.relpath(deck, ROOT)} -c Mach={args.mach} "
        f"-c H={args.h_ft:g}ft`: {statistics.median(runs):.2f} s (median of {len(runs)}, "
        f"min {min(runs):.2f} s; target < 1 s)"
    )


if __name__ == "__main__":
    main()
