"""The Stevens & Lewis F-16's aerodynamics as a symflight deck (tables, body axes, CG).

Written from ``tests/data/f16_stevens_lewis.yaml`` into the deck format (SI numbers, angles
of breakpoints in degrees): every table term of the book's build-up is one ``tables``
entry, the polynomial ones (C_Y, the C_Z elevator term) derivatives per radian.  The
engine (thrust tables with the power lag) is not part of the deck format yet: a
constant-thrust placeholder stands in for it, so only the aerodynamic forces and
moments are compared (``tests/test_f16_aero.py``).
"""

from __future__ import annotations

import math

import yaml
from reference_f16 import DATA_FILE, FT, LBF, SLUG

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
    per_ail, per_rdr = _RAD / 20.0, _RAD / 30.0  # d(ail/20)/d(ail in rad) …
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
            "elevator": -0.19 / 25.0 * _RAD,
            "tables": {
                "base": _alpha_table(alphas, a["CZ"]["data"]),
                "beta2": _alpha_table(alphas, a["CZ"]["data"], times={"beta": 2}, scale=cz_beta2),
                "q": _alpha_table(alphas, d["CZq"], times={"q_hat": 1}),
            },
        },
        "CY": {
            "beta": -0.02 * _RAD,
            "aileron": 0.021 * per_ail,
            "rudder": 0.086 * per_rdr,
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


def deck_text(xcg: float = 0.35, engine: bool = False) -> str:
    """The F-16 deck (aerodynamics as the book's; its turbine with ``engine``, else a
    placeholder power law) as YAML text."""
    tree = yaml.safe_load(DATA_FILE.read_text(encoding="utf-8"))
    mp, geo = tree["mass_properties"], tree["geometry"]
    inertia = SLUG * FT**2
    deck = {
        "name": "F-16 (Stevens & Lewis), aerodynamics",
        "model": "six_dof",
        "mass": {
            "m": mp["mass_slug"] * SLUG,
            "Iyy": mp["Iyy_slug_ft2"] * inertia,
            "Ixx": mp["Ixx_slug_ft2"] * inertia,
            "Izz": mp["Izz_slug_ft2"] * inertia,
            "Ixz": mp["Ixz_slug_ft2"] * inertia,
            "xcg": xcg,
        },
        "geometry": {"S": geo["S_ft2"] * FT**2, "c": geo["cbar_ft"] * FT, "b": geo["b_ft"] * FT},
        "aero": aero_section(tree),
        "propulsion": (
            {
                "turbine": turbine_section(tree),
                "h_x": mp["engine_angular_momentum_hx_slug_ft2_s"] * inertia,
            }
            if engine
            else {"T_max": 12680 * LBF, "V_0": 150.0, "n_V": 0, "n_rho": 1}
        ),
        "environment": {"gravity": f"{mp['g0_ft_s2']} ft/s^2"},
        "controls": {
            "elevator": {"min": "-25 deg", "max": "25 deg"},
            "aileron": {"min": "-21.5 deg", "max": "21.5 deg"},
            "rudder": {"min": "-30 deg", "max": "30 deg"},
        },
        "limits": {"alpha": {"min": "-20 deg", "max": "90 deg"}},
        "flying_qualities": {"class": "IV", "category": "A"},
    }
    return yaml.safe_dump(deck, sort_keys=False)
