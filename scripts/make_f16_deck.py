"""Write ``aircraft/f16.yaml`` from the team's F-16 data file (the book's tables).

Every table term of the book's build-up (subroutines CX … DAMP) becomes one ``tables``
entry of the deck format; the polynomial ones (C_Y, the C_Z elevator term) are
derivatives per radian.  ``python scripts/make_f16_deck.py`` rewrites the deck;
``--check`` says whether it is up to date (the tests run it).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
#: the team's data file; the tests keep a byte-identical copy
DATA_FILE = ROOT / "tests" / "data" / "f16_stevens_lewis.yaml"

_RAD = 180.0 / math.pi  # per-degree coefficients times this are per-radian


def _table(rows: str, data: list, row_key: str, row_breaks: list, alphas: list, **extra) -> dict:
    """A 2-D table ``data[i_row][j_alpha]`` as a deck table term."""
    return {
        "breakpoints": {row_key: row_breaks, "alpha": alphas},
        "units": {row_key: "deg", "alpha": "deg"},
        "data": data,
        **extra,
    }


def _alpha_table(alphas: list, values: list, **extra) -> dict:
    return {"breakpoints": {"alpha": alphas}, "units": {"alpha": "deg"}, "data": values, **extra}


def _per_deg(value: float) -> str:
    """A derivative per degree as the deck writes it (``-0.02 /deg``)."""
    return f"{value:.12g} /deg"


def _damping(aero: dict, alphas: list) -> dict[str, list]:
    rows = dict(zip(aero["DAMP"]["row_names"], aero["DAMP"]["data"], strict=True))
    return rows


def aero_section(tree: dict) -> dict:
    """The deck's ``aero`` section from the data file's tree."""
    a = tree["aero"]
    bp = a["breakpoints"]
    alphas, els = bp["alpha_deg"], bp["el_deg"]
    babs, bfull = bp["beta_abs_deg"], bp["beta_deg"]
    d = _damping(a, alphas)
    cz_beta2 = -((_RAD / 57.3) ** 2)  # CZ(α)·(1 − (β_deg/57.3)²): the β² part
    return {
        "axes": "body",
        "x_ref": tree["geometry"]["xcg_ref"],
        "rates": {"length": "c", "factor": 2, "speed": "airspeed"},
        "CX": {
            "tables": {
                "base": _table("el", a["CX"]["data"], "elevator", els, alphas),
                "q": _alpha_table(alphas, d["CXq"], times={"q_hat": 1}),
            }
        },
        "CZ": {
            "elevator": _per_deg(-0.19 / 25.0),
            "tables": {
                "base": _alpha_table(alphas, a["CZ"]["data"]),
                "beta2": _alpha_table(alphas, a["CZ"]["data"], times={"beta": 2}, scale=cz_beta2),
                "q": _alpha_table(alphas, d["CZq"], times={"q_hat": 1}),
            },
        },
        "CY": {
            "beta": _per_deg(-0.02),
            "aileron": _per_deg(0.021 / 20.0),
            "rudder": _per_deg(0.086 / 30.0),
            "tables": {
                "r": _alpha_table(alphas, d["CYr"], times={"r_hat": 1}),
                "p": _alpha_table(alphas, d["CYp"], times={"p_hat": 1}),
            },
        },
        "Cm": {
            "tables": {
                "base": _table("el", a["CM"]["data"], "elevator", els, alphas),
                "q": _alpha_table(alphas, d["Cmq"], times={"q_hat": 1}),
            }
        },
        "Cl": _lateral(a, "CL", "DLDA", "DLDR", d["Clr"], d["Clp"], alphas, babs, bfull),
        "Cn": _lateral(a, "CN", "DNDA", "DNDR", d["Cnr"], d["Cnp"], alphas, babs, bfull),
    }


def _lateral(a, base, ail, rdr, damp_r, damp_p, alphas, babs, bfull) -> dict:
    per_ail, per_rdr = _RAD / 20.0, _RAD / 30.0
    return {
        "tables": {
            "base": _table("b", a[base]["data"], "beta", babs, alphas, symmetry={"beta": "odd"}),
            "aileron": _table(
                "b", a[ail]["data"], "beta", bfull, alphas, times={"aileron": 1}, scale=per_ail
            ),
            "rudder": _table(
                "b", a[rdr]["data"], "beta", bfull, alphas, times={"rudder": 1}, scale=per_rdr
            ),
            "r": _alpha_table(alphas, damp_r, times={"r_hat": 1}),
            "p": _alpha_table(alphas, damp_p, times={"p_hat": 1}),
        }
    }


def turbine_section(tree: dict) -> dict:
    """The book's engine: thrust tables (lbf) of Mach and altitude, and its gearing."""
    engine = tree["engine"]["thrust"]
    out = {}
    for key, name in (("idle", "idle"), ("mil", "military"), ("max", "maximum")):
        t = engine[key]
        out[name] = {
            "breakpoints": {"Mach": t["row_breakpoints"], "H": t["col_breakpoints"]},
            "units": {"H": "ft"},
            "data": t["data"],
            "data_unit": "lbf",
        }
    # TGEAR: 64.94·δt to 0.77, then 217.38·δt − 117.38 (100 % at 1), linear beyond; the
    # two lines miss each other by 0.0012 % at 0.77 (50.0038 against 50.0026), so the
    # table steps down within 1e-6 of throttle there and is exact on both sides
    knee = 0.77 + 1e-6
    out["gearing"] = {
        "breakpoints": {"throttle": [0.0, 0.77, knee, 1.0]},
        "data": [0.0, 64.94 * 0.77, 217.38 * knee - 117.38, 217.38 - 117.38],
    }
    return out


def deck_tree(data_file: Path = DATA_FILE, xcg: float = 0.35) -> dict:
    """The F-16 deck as a tree (units as the book writes them: slug, ft, lbf, deg)."""
    tree = yaml.safe_load(Path(data_file).read_text(encoding="utf-8"))
    mp, geo = tree["mass_properties"], tree["geometry"]
    return {
        "name": "F-16 (Stevens & Lewis)",
        "description": "Stevens, Lewis & Johnson, Aircraft Control and Simulation, 3rd ed., "
        "App. A (NASA TP-1538 data)",
        "model": "six_dof",
        "mass": {
            "m": f"{mp['mass_slug']} slug",
            "Iyy": f"{mp['Iyy_slug_ft2']} slug ft^2",
            "Ixx": f"{mp['Ixx_slug_ft2']} slug ft^2",
            "Izz": f"{mp['Izz_slug_ft2']} slug ft^2",
            "Ixz": f"{mp['Ixz_slug_ft2']} slug ft^2",
            "xcg": xcg,
        },
        "geometry": {
            "S": f"{geo['S_ft2']} ft^2",
            "c": f"{geo['cbar_ft']} ft",
            "b": f"{geo['b_ft']} ft",
        },
        "aero": aero_section(tree),
        "propulsion": {
            "turbine": turbine_section(tree),
            "h_x": f"{mp['engine_angular_momentum_hx_slug_ft2_s']} slug ft^2/s",
        },
        "environment": {"gravity": f"{mp['g0_ft_s2']} ft/s^2"},
        "controls": {
            "elevator": {"min": "-25 deg", "max": "25 deg"},
            "aileron": {"min": "-21.5 deg", "max": "21.5 deg"},
            "rudder": {"min": "-30 deg", "max": "30 deg"},
        },
        "limits": {"alpha": {"min": "-20 deg", "max": "90 deg"}},
        "flying_qualities": {"class": "IV", "category": "A"},
    }


HEADER = """\
# The F-16 of Stevens, Lewis & Johnson, "Aircraft Control and Simulation" (3rd ed. 2016,
# Sec. 3.5-3.6 and App. A), from NASA TP-1538's wind-tunnel data: body-axis tables of
# alpha, beta and the surfaces, damping tables times the rates (k = 2, V* = airspeed), the
# moments referred to 0.35 c and moved to mass.xcg, the turbine with its power lag, the
# engine's angular momentum and the book's gravity.  Written by scripts/make_f16_deck.py
# from tests/data/f16_stevens_lewis.yaml (the team's transcription, with the book's values
# where transcriptions differ); do not edit by hand: run the script.
"""


class _Dumper(yaml.SafeDumper):
    """Breakpoint lists written out each time (no YAML anchors), number rows on one line."""

    def ignore_aliases(self, data: object) -> bool:
        return True


def deck_text(data_file: Path = DATA_FILE, xcg: float = 0.35) -> str:
    """The deck file's text."""
    tree = deck_tree(data_file, xcg)
    body = yaml.dump(tree, Dumper=_Dumper, sort_keys=False, default_flow_style=None, width=100)
    return HEADER + body


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=str(DATA_FILE), help="the F-16 data file")
    parser.add_argument("--out", default=str(ROOT / "aircraft" / "f16.yaml"))
    parser.add_argument("--check", action="store_true", help="exit 1 if --out differs")
    args = parser.parse_args()
    text = deck_text(Path(args.data))
    if args.check:
        same = Path(args.out).exists() and Path(args.out).read_text(encoding="utf-8") == text
        print(f"{args.out}: {'up to date' if same else 'differs from the data file'}")
        raise SystemExit(0 if same else 1)
    Path(args.out).write_text(text, encoding="utf-8")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
