"""Run by tests/test_import_jsbsim.py in a subprocess per aircraft (JSBSim can crash on
some models): every imported term of AIRCRAFT, evaluated here independently (its table by
a plain multilinear interpolation clamped at the ends, its ``times`` as powers of the
variables read from JSBSim's own properties), times q̄S (·b, ·c̄), against JSBSim's value
of the function it came from (``aero/coefficient/...``) at a few states set through
JSBSim's initial conditions.  Prints one JSON object: terms compared, worst relative
difference, the differences beyond 1e-12.

``python tests/jsbsim_terms_check.py AIRCRAFT``
"""

from __future__ import annotations

import itertools
import json
import math
import os
import sys

import jsbsim
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import jsbsim_fakes as fakes  # noqa: E402

from symflight.io.jsbsim.aero import properties_read  # noqa: E402
from symflight.io.jsbsim.importer import Parts, import_aircraft  # noqa: E402
from symflight.io.jsbsim.xmlio import load_aircraft  # noqa: E402

ROOT = jsbsim.get_default_root_dir()
#: (altitude ft, KCAS, alpha deg, beta deg, p, q, r rad/s)
STATES = [
    (10000.0, 250.0, 4.0, 2.0, 0.05, 0.02, -0.03),
    (30000.0, 280.0, -1.5, -3.0, -0.1, -0.01, 0.04),
    (2000.0, 160.0, 9.0, 0.5, 0.0, 0.05, 0.01),
]
_UNIT = {"deg": 180.0 / math.pi, "ft": 1.0 / 0.3048}


def _weights(bp: list[float], x: float) -> list[tuple[int, float]]:
    x = min(max(x, bp[0]), bp[-1])
    i = max(0, min(len(bp) - 2, int(np.searchsorted(bp, x, side="right")) - 1))
    w = (x - bp[i]) / (bp[i + 1] - bp[i])
    return [(i, 1.0 - w), (i + 1, w)]


class Values:
    def __init__(self, fdm, substitutions):
        p = fdm.get_property_value
        self.v = {
            "alpha": p("aero/alpha-rad"),
            "beta": p("aero/beta-rad"),
            "Mach": p("velocities/mach"),
            "H": p("position/h-sl-ft") * 0.3048,
            "CL_squared": p("aero/cl-squared"),
            "p_hat": p("aero/bi2vel") * p("velocities/p-aero-rad_sec"),
            "r_hat": p("aero/bi2vel") * p("velocities/r-aero-rad_sec"),
            "q_hat": p("aero/ci2vel") * p("velocities/q-aero-rad_sec"),
            "alphadot_hat": p("aero/ci2vel") * p("aero/alphadot-rad_sec"),
            "h_b_mac": p("aero/h_b-mac-ft"),
            "h_b_cg": p("aero/h_b-cg-ft"),
        }
        for prop, (var, factor) in substitutions.items():
            self.v[var.removeprefix("abs(").removesuffix(")")] = (
                p(prop.replace("/mag-", "/")) / factor
            )

    def __call__(self, name: str) -> float:
        if name.startswith("abs("):
            return abs(self(name[4:-1]))
        return self.v[name]

    def table(self, t: dict) -> float:
        names = list(t["breakpoints"])
        units = t.get("units", {})
        xs = [self(n) * _UNIT.get(units.get(n), 1.0) for n in names]
        out = 0.0
        grid = [_weights(t["breakpoints"][n], x) for n, x in zip(names, xs, strict=True)]
        for combo in itertools.product(*grid):
            d, w = t["data"], 1.0
            for i, wi in combo:
                d, w = d[i], w * wi
            out += w * d
        return out * t.get("scale", 1.0)

    def term(self, term: dict) -> float:
        value = self.table(term["table"]) if "table" in term else term["value"]
        for name, power in (term.get("times") or {}).items():
            value *= self(name) ** power
        return value


def check(aircraft: str) -> dict:
    parts = Parts(fakes.mass, fakes.engines, fakes.controls)
    imported = import_aircraft(aircraft, ROOT, parts)
    aero = imported.deck["aero"]
    compared, worst, diffs = 0, 0.0, []
    for h, kcas, alpha, beta, p, q, r in STATES:
        fdm = jsbsim.FGFDMExec(ROOT)
        fdm.set_debug_level(0)
        fdm.load_model(aircraft)
        for key, value in (("h-sl-ft", h), ("vc-kts", kcas), ("alpha-deg", alpha),
                           ("beta-deg", beta), ("p-rad_sec", p), ("q-rad_sec", q),
                           ("r-rad_sec", r)):  # fmt: skip
            fdm[f"ic/{key}"] = value
        fdm.run_ic()
        root = load_aircraft(aircraft, ROOT).root
        read = properties_read(root.find("aerodynamics"))
        control = fakes.controls(
            root, None, [x for x in read if x.startswith(("fcs/", "gear/", "systems/"))]
        )
        values = Values(fdm, control.substitutions)
        for name, function in aero.get("functions", {}).items():
            values.v[name] = sum(values.term(t) for t in function["terms"].values())
        qs = fdm["aero/qbar-psf"] * fdm["metrics/Sw-sqft"]
        b, c = fdm["metrics/bw-ft"], fdm["metrics/cbarw-ft"]
        scale = {"CD": qs, "CY": qs, "CL": qs, "Cl": qs * b, "Cm": qs * c, "Cn": qs * b}
        sums: dict[str, float] = {}
        for coefficient, block in aero.items():
            for name, term in block.get("terms", {}).items() if coefficient in scale else ():
                source = imported.comments.get(("aero", coefficient, "terms", name), "")
                if source.startswith("aero/"):
                    sums[source] = sums.get(source, 0.0) + values.term(term) * scale[coefficient]
        for source, mine in sums.items():
            theirs = fdm[source]
            error = abs(mine - theirs) / max(abs(theirs), 1e-3 * qs)
            compared += 1
            worst = max(worst, error)
            if error > 1e-12:
                diffs.append([source, mine, theirs])
    return {"compared": compared, "worst": worst, "diffs": diffs[:5]}


if __name__ == "__main__":
    print(json.dumps(check(sys.argv[1])))
