"""The stability report: one source of numbers, verdicts at the boundaries, files, CLI."""

from __future__ import annotations

import dataclasses
import json
import math
from html.parser import HTMLParser
from pathlib import Path

import pytest
from scipy.optimize import brentq

from symflight.cli import main
from symflight.errors import UsageError
from symflight.io.names import slugify
from symflight.report import build_report, stability_report, write_report
from symflight.report.compliance import flying_qualities_section
from symflight.report.content import document
from symflight.report.html import render_html
from symflight.report.markdown import render_markdown

A310 = "aircraft/a310.yaml"
COND = {"V": 250, "H": 4000}
PNG = b"\x89PNG\r\n\x1a\n"
FIGURES = {
    "pole_map",
    "phasor_short_period",
    "phasor_phugoid",
    "sp_chart",
    "freq_damping",
    "response_alpha",
    "response_V",
    "response_elevator",
    "sensitivities",
    "sensitivity_levels",
}


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """The A310 report, built and written once for the module (all formats)."""
    report = build_report(A310, COND)
    out = tmp_path_factory.mktemp("report")
    files = write_report(report, out)
    return report, out, files


@pytest.fixture(scope="module")
def a310_modes():
    report = build_report(A310, COND, responses=False)
    return {m.name: m for m in report.modes}, report


# -------------------------------------------------------------- files
def test_every_figure_file_is_written_and_non_empty(written):
    report, out, files = written
    data = json.loads((out / "report.json").read_text())
    assert {f["name"] for f in data["figures"]} == FIGURES
    for fig in data["figures"]:
        blob = (out / fig["file"]).read_bytes()
        assert blob[:8] == PNG and len(blob) > 15_000, fig["file"]
        assert fig["title"] and fig["caption"]
    for name in ("alpha", "V", "elevator"):
        csv = out / f"response_{name}.csv"
        assert csv.stat().st_size > 50_000
    html = (out / "report.html").read_text()
    assert html.count('src="data:image/png;base64,') == len(FIGURES)
    md = (out / "report.md").read_text()
    for fig in data["figures"]:
        assert f"]({fig['file']})" in md


def test_figures_drawn_in_the_forked_child_are_the_serial_ones(written):
    """render_all draws the responses in a child process; the bytes equal a serial drawing."""
    from symflight.report import figures

    report, out, _ = written
    job = next(j for j in figures._jobs(report) if j[0] == "response_alpha")
    with figures._style():
        serial = figures.png(job[3]())
    assert serial == (out / "response_alpha.png").read_bytes()


class _Balance(HTMLParser):
    VOID = {"meta", "img", "br", "hr", "link", "input"}

    def __init__(self):
        super().__init__()
        self.stack: list[str] = []
        self.errors: list[str] = []

    def handle_starttag(self, tag, attrs):
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag):
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.stack[-1:] or 'nothing'}")
        else:
            self.stack.pop()


def test_html_is_well_formed_and_has_the_six_sections(written):
    _, out, _ = written
    html = (out / "report.html").read_text()
    parser = _Balance()
    parser.feed(html)
    assert parser.errors == [] and parser.stack == []
    assert html.startswith("<!DOCTYPE html>")
    for i, title in enumerate(
        [
            "Flight condition and trim",
            "Linear model",
            "Modes",
            "Analytic approximations",
            "MIL-F-8785C compliance",
            "Time responses",
        ],
        1,
    ):
        assert f"{i}. {title}</h2>" in html


def test_json_carries_every_number_shown(written):
    """HTML and Markdown are pure functions of report.json (and the PNGs): re-rendered, identical."""
    _, out, _ = written
    data = json.loads((out / "report.json").read_text())
    assert render_markdown(data) == (out / "report.md").read_text()
    images = {f["name"]: (out / f["file"]).read_bytes() for f in data["figures"]}
    assert render_html(data, images) == (out / "report.html").read_text()


def test_report_numbers_are_the_linearize_json_numbers(written, capsys):
    _, out, _ = written
    data = json.loads((out / "report.json").read_text())
    assert main(["linearize", A310, "-c", "V=250", "-c", "H=4000", "--json"]) == 0
    lin = json.loads(capsys.readouterr().out)
    for key in (
        "A",
        "B",
        "states",
        "inputs",
        "state_units",
        "input_units",
        "eigenvalues",
        "modes",
        "outputs",
        "condition",
        "aircraft",
        "units",
    ):
        assert data[key] == lin[key], key
    for key in ("states", "controls", "residual", "converged", "status"):
        assert data["trim"][key] == lin["trim"][key]
    # the tables are read from those very numbers
    sp = next(m for m in lin["modes"] if m["name"] == "short_period")
    fq = data["flying_qualities"]
    assert fq["inputs"]["zeta_sp"] == sp["zeta"] and fq["inputs"]["omega_sp"] == sp["wn"]
    assert fq["inputs"]["n_alpha"] == lin["outputs"]["n_alpha"]
    exact = {(r["mode"], r["quantity"]): r["exact"] for r in data["approximations"]["rows"]}
    assert exact[("short_period", "zeta")] == sp["zeta"]
    eig = sorted([[e["re"], e["im"]] for e in data["eigenvalue_table"]])
    assert eig == sorted(lin["eigenvalues"])
    ts = data["trim_summary"]
    assert ts["alpha_deg"] == pytest.approx(math.degrees(lin["trim"]["states"]["alpha"]), rel=1e-15)
    assert ts["throttle_percent"] == pytest.approx(100 * lin["trim"]["controls"]["throttle"])


def test_api_returns_the_same_data_without_files(written, tmp_path, monkeypatch):
    _, out, _ = written
    monkeypatch.chdir(tmp_path)
    root = Path(__file__).resolve().parent.parent
    data = stability_report(root / A310, {"V": "250 m/s", "H": "4 km"})
    assert list(tmp_path.iterdir()) == []
    saved = json.loads((out / "report.json").read_text())
    assert data["A"] == saved["A"] and data["modes"] == saved["modes"]
    assert data["flying_qualities"]["verdicts"] == saved["flying_qualities"]["verdicts"]
    assert data["figures"] == []
    assert [s["name"] for s in data["simulations"]] == ["alpha", "V", "elevator"]


def test_trim_section_in_degrees_percent_and_si(written):
    report, _, _ = written
    ts = report.data["trim_summary"]
    assert ts["alpha_deg"] == pytest.approx(2.2672, abs=1e-4)
    assert ts["elevator_deg"] == pytest.approx(-2.6880, abs=1e-4)
    assert ts["throttle_percent"] == pytest.approx(80.347, abs=1e-3)
    assert ts["thrust"] == pytest.approx(128943.27, rel=1e-6)
    assert ts["Mach"] == pytest.approx(0.77023, abs=1e-5)
    assert ts["L_over_D"] == pytest.approx(9.1219, abs=1e-4)
    assert ts["residual"] < 1e-12 and ts["converged"]
    text = render_markdown(report.data)
    assert "| Angle of attack α | 2.267 | deg |" in text
    assert "| Throttle | 80.35 | % |" in text


def test_modes_table_and_shapes(written):
    report, _, _ = written
    data = report.data
    rows = {r["mode"] for r in data["eigenvalue_table"]}
    assert rows == {"short_period", "phugoid", "height"}
    assert all(r["stable"] for r in data["eigenvalue_table"])
    assert [r["oscillatory"] for r in data["eigenvalue_table"]] == [True] * 4 + [False]
    for shape in data["mode_shapes"]:
        mags = [c["magnitude"] for c in shape["components"].values()]
        assert max(mags) == 1.0
        assert shape["components"][shape["reference"]]["phase_deg"] == 0.0
    sp = next(s for s in data["mode_shapes"] if s["mode"] == "short_period")
    # the short period is α and pitch; speed hardly moves
    assert sp["reference"] == "alpha" and sp["components"]["V"]["magnitude"] < 0.02
    ph = next(s for s in data["mode_shapes"] if s["mode"] == "phugoid")
    # the phugoid: V/V_E and γ of the same order, γ about 90° behind the speed
    assert 0.5 < ph["components"]["V"]["magnitude"] < 1.0
    assert ph["components"]["gamma"]["phase_deg"] - ph["components"]["V"]["phase_deg"] == (
        pytest.approx(-95, abs=10)
    )


def test_simulation_summaries_in_the_report(written):
    report, _, _ = written
    sims = {s["name"]: s for s in report.data["simulations"]}
    assert sims["alpha"]["perturbation"] == {"alpha": pytest.approx(math.radians(1.0))}
    assert sims["V"]["perturbation"] == {"V": 10.0}
    assert sims["elevator"]["steps"]["elevator"] == pytest.approx(math.radians(-0.1))
    assert all(s["duration"] == 400.0 for s in sims.values())
    # 1° of α: linear and nonlinear within 2 % of the response in every state
    assert max(sims["alpha"]["relative_difference"].values()) < 0.02


# ---------------------------------------------------------- approximations
@pytest.mark.parametrize(
    "deck, cond",
    [
        ("a310.yaml", {"V": 250, "H": 4000}),
        ("mirage.yaml", {"V": 250, "H": 4000}),
        ("vant.yaml", {"V": 33, "H": 500}),
    ],
)
def test_short_period_approximation_where_its_assumptions_hold(deck, cond):
    """C_mα̇ = 0 and no thrust moment: the 2x2 ω_n and ζ within 0.5 % of the exact ones."""
    over = {"aero.Cm.alphadot": 0, "propulsion.z_F": 0, "propulsion.x_F": 0}
    data = stability_report(f"aircraft/{deck}", cond, overrides=over, responses=False)
    rows = {(r["mode"], r["quantity"], r["method"][:3]): r for r in data["approximations"]["rows"]}
    for q in ("omega_n", "zeta"):
        r = rows[("short_period", q, "2×2")]
        assert abs(r["difference_percent"]) < 0.5, (deck, q, r)
        assert r["difference_percent"] == pytest.approx(
            100 * (r["approximation"] - r["exact"]) / abs(r["exact"])
        )


@pytest.mark.parametrize(
    "deck, cond, low, high",
    [
        ("a310.yaml", {"V": 250, "H": 4000}, -16, -10),
        ("mirage.yaml", {"V": 250, "H": 4000}, -25, -18),
        ("vant.yaml", {"V": 33, "H": 500}, -16, -10),
    ],
)
def test_shipped_decks_cm_alphadot_explains_the_damping_gap(deck, cond, low, high):
    """With the decks as shipped the 2x2 ζ is 10-25 % low; adding C_mα̇ back closes the gap."""
    data = stability_report(f"aircraft/{deck}", cond, responses=False)
    rows = {(r["mode"], r["quantity"], r["method"][:3]): r for r in data["approximations"]["rows"]}
    assert abs(rows[("short_period", "omega_n", "2×2")]["difference_percent"]) < 0.1
    zeta = rows[("short_period", "zeta", "2×2")]
    assert low < zeta["difference_percent"] < high
    reason = data["approximations"]["short_period"]["reasons"][0]
    assert reason.startswith("C_mα̇")
    corrected = float(reason.split("gives ζ ≈ ")[1].split(" ")[0])
    assert corrected == pytest.approx(zeta["exact"], rel=0.01)
    # the height mode closed form is good to 10 %, the engine note says 2n_rho - n_V
    h = rows[("height", "lambda", "clo")]
    assert abs(h["difference_percent"]) < 10
    assert "2n_ρ − n_V" in data["approximations"]["engine"]["text"]


# ------------------------------------------------------- MIL-F-8785C Levels
def _fq(
    modes, *, zeta_sp=None, omega_sp=None, n_alpha=10.0, zeta_p=0.1, omega_p=0.05, cls="I", cat="A"
):
    sp = dataclasses.replace(
        modes["short_period"],
        zeta=zeta_sp if zeta_sp is not None else 0.7,
        wn=omega_sp if omega_sp is not None else math.sqrt(n_alpha),
    )
    ph = dataclasses.replace(modes["phugoid"], zeta=zeta_p, wn=omega_p)
    return flying_qualities_section(sp, ph, n_alpha, cls, cat)


def _level(section, criterion):
    return next(v for v in section["verdicts"] if v["criterion"] == criterion)["level"]


REL = 1e-6

# (category, limit value, bound, Level just inside, Level just outside)
DAMPING = [
    *[
        (c, *row)
        for c in ("A", "C")
        for row in [
            (0.35, "min", 1, 2),
            (1.30, "max", 1, 2),
            (0.25, "min", 2, 3),
            (2.00, "max", 2, 3),
            (0.15, "min", 3, 4),
        ]
    ],
    ("B", 0.30, "min", 1, 2),
    ("B", 2.00, "max", 1, 3),
    ("B", 0.20, "min", 2, 3),
    ("B", 0.15, "min", 3, 4),
]


def _around(value, bound):
    inside = value * (1 + REL) if bound == "min" else value * (1 - REL)
    outside = value * (1 - REL) if bound == "min" else value * (1 + REL)
    return inside, outside


@pytest.mark.parametrize("cat, value, bound, lin, lout", DAMPING)
def test_short_period_damping_levels_at_every_boundary(a310_modes, cat, value, bound, lin, lout):
    modes, _ = a310_modes
    inside, outside = _around(value, bound)
    s_in = _fq(modes, zeta_sp=inside, cat=cat)
    s_out = _fq(modes, zeta_sp=outside, cat=cat)
    assert _level(s_in, "short_period_damping") == lin
    assert _level(s_out, "short_period_damping") == lout
    v = next(v for v in s_in["verdicts"] if v["criterion"] == "short_period_damping")
    assert v["limit_value"] == value or lin == 4


# (category, classes, quantity, limit, bound, n_alpha or omega to hold, inside, outside)
FREQUENCY = [
    *[
        (c, "I", "CAP", *row)
        for c, rows in {
            "A": [(0.28, "min", 1, 2), (3.6, "max", 1, 2), (0.16, "min", 2, 4), (10, "max", 2, 3)],
            "B": [
                (0.085, "min", 1, 2),
                (3.6, "max", 1, 2),
                (0.038, "min", 2, 4),
                (10, "max", 2, 3),
            ],
            "C": [(0.16, "min", 1, 2), (3.6, "max", 1, 2), (0.096, "min", 2, 4), (10, "max", 2, 3)],
        }.items()
        for row in rows
    ],
    ("A", "IV", "omega_sp", 1.0, "min", 1, 2),
    ("A", "IV", "omega_sp", 0.6, "min", 2, 3),
    *[("C", c, "omega_sp", 0.87, "min", 1, 2) for c in ("I", "II-C", "IV")],
    *[("C", c, "omega_sp", 0.6, "min", 2, 4) for c in ("I", "II-C", "IV")],
    *[("C", c, "omega_sp", 0.7, "min", 1, 2) for c in ("II-L", "III")],
    *[("C", c, "omega_sp", 0.4, "min", 2, 3) for c in ("II-L", "III")],
    *[("C", c, "n_alpha", 2.7, "min", 1, 2) for c in ("I", "II-C", "IV")],
    *[("C", c, "n_alpha", 1.7, "min", 2, 3) for c in ("I", "II-C", "IV")],
    *[("C", c, "n_alpha", 2.0, "min", 1, 2) for c in ("II-L", "III")],
    *[("C", c, "n_alpha", 1.0, "min", 2, 3) for c in ("II-L", "III")],
]


def _frequency_point(quantity, value, cat, cls):
    """(omega_sp, n_alpha) with ``quantity`` = value and the other limits comfortably met."""
    if quantity == "CAP":
        n_a = 10.0
        return math.sqrt(value * n_a), n_a
    if quantity == "n_alpha":
        return math.sqrt(value), value  # CAP = 1
    # an omega floor: CAP inside the Level being tested, n/α above its floors
    if cat == "A":
        return value, value**2  # CAP = 1
    n_a = 1.2 if (cls in ("II-L", "III") and value == 0.4) else 3.0
    return value, n_a


@pytest.mark.parametrize("cat, cls, quantity, value, bound, lin, lout", FREQUENCY)
def test_short_period_frequency_levels_at_every_boundary(
    a310_modes, cat, cls, quantity, value, bound, lin, lout
):
    modes, _ = a310_modes
    levels = []
    omega0, n_a0 = _frequency_point(quantity, value, cat, cls)
    for v in _around(value, bound):
        omega, n_a = {
            "CAP": (math.sqrt(v * n_a0), n_a0),
            "omega_sp": (v, n_a0),
            "n_alpha": (omega0, v),
        }[quantity]
        levels.append(
            _level(
                _fq(modes, omega_sp=omega, n_alpha=n_a, cls=cls, cat=cat), "short_period_frequency"
            )
        )
    assert levels == [lin, lout]


@pytest.mark.parametrize(
    "zeta_in, zeta_out, lin, lout",
    [
        (0.04 * (1 + REL), 0.04 * (1 - REL), 1, 2),
        (1e-6, -1e-6, 2, 3),
        # T2 = 0.693/|ζω_n| = 55 s at ω_n = 0.05 rad/s
        (-math.log(2) / (55 * 0.05) * (1 - REL), -math.log(2) / (55 * 0.05) * (1 + REL), 3, 4),
    ],
)
def test_phugoid_levels_at_every_boundary(a310_modes, zeta_in, zeta_out, lin, lout):
    modes, _ = a310_modes
    assert _level(_fq(modes, zeta_p=zeta_in), "phugoid_damping") == lin
    assert _level(_fq(modes, zeta_p=zeta_out), "phugoid_damping") == lout


def test_level_2_verdict_names_the_failed_level_1_limit_and_is_shown(a310_modes):
    modes, report = a310_modes
    data = dict(report.data)
    data["flying_qualities"] = {
        **data["flying_qualities"],
        **_fq(modes, zeta_sp=0.28, cat="B", cls="III"),
    }
    v = next(
        v for v in data["flying_qualities"]["verdicts"] if v["criterion"] == "short_period_damping"
    )
    assert v["level"] == 2 and v["limit_value"] == 0.2
    assert v["margin"] == pytest.approx(0.08)
    assert v["failed_limit_value"] == 0.3 and v["failed_margin"] == pytest.approx(-0.02)
    md = render_markdown(data)
    assert "| Level 2 | Level 2 requires ζ_sp ≥ 0.2 (3.2.2.1.2, Cat B) | +0.08 |" in md
    assert "Level 1 requires ζ_sp ≥ 0.3 (3.2.2.1.2, Cat B)" in md


def _zeta_sp(cm_q):
    data = stability_report(A310, COND, overrides={"aero.Cm.q": cm_q}, responses=False)
    return data["flying_qualities"]["inputs"]["zeta_sp"], data


def test_end_to_end_level_flip_at_the_cat_b_damping_boundary():
    """Drive ζ_sp across 0.30 with --set aero.Cm.q: Level 1 just inside, Level 2 just outside."""
    cm_q = brentq(lambda c: _zeta_sp(c)[0] - 0.30, -1.0, 0.0, xtol=1e-12)
    for c, level in ((cm_q * (1 + 1e-4), 1), (cm_q * (1 - 1e-4), 2)):
        zeta, data = _zeta_sp(c)
        v = data["flying_qualities"]["verdicts"][0]
        assert v["level"] == level, (c, zeta)
        assert abs(zeta - 0.30) < 1e-3
        expect = "zeta_sp >= 0.3" if level == 1 else "zeta_sp >= 0.2"
        assert expect in v["limit"]


def test_end_to_end_phugoid_level_1_boundary_via_drag():
    def zeta_p(cd0):
        data = stability_report(A310, COND, overrides={"aero.CD.zero": cd0}, responses=False)
        return data["flying_qualities"]["inputs"]["zeta_p"], data

    cd0 = brentq(lambda c: zeta_p(c)[0] - 0.04, 0.005, 0.0175, xtol=1e-14)
    assert zeta_p(cd0 * 1.001)[1]["flying_qualities"]["verdicts"][2]["level"] == 1
    assert zeta_p(cd0 * 0.999)[1]["flying_qualities"]["verdicts"][2]["level"] == 2


def test_split_short_period_is_flagged_and_overall_level_is_worst():
    """Statically unstable (C_mα > 0): a divergent real root; the report says so."""
    data = stability_report(A310, COND, overrides={"aero.Cm.alpha": 0.2}, responses=False)
    fq = data["flying_qualities"]
    assert fq["worst_level"] == 4
    assert any("is not oscillatory and diverges" in w for w in fq["warnings"])
    sp = next(m for m in data["modes"] if m["name"] == "short_period")
    assert len(sp["eigenvalues"]) == 2 and not sp["stable"]
    assert not all(m["stable"] for m in data["modes"])
    md = render_markdown(data)
    assert "UNSTABLE" in md and "- Warning: The " in md
    assert stability_report(A310, COND, responses=False)["flying_qualities"]["warnings"] == []


def test_class_and_category_options_override_the_deck():
    data = stability_report(A310, COND, airplane_class="iv", category="c", responses=False)
    fq = data["flying_qualities"]
    assert (fq["airplane_class"], fq["category"]) == ("IV", "C")
    assert fq["class_source"] == "option" and fq["chart"]["source"] == "Figure 3"
    deck = stability_report(A310, COND, responses=False)["flying_qualities"]
    assert (deck["airplane_class"], deck["category"], deck["class_source"]) == ("III", "B", "deck")
    with pytest.raises(UsageError, match="unknown airplane class 'V'"):
        stability_report(A310, COND, airplane_class="V")


def test_document_renders_without_figures_and_slug():
    data = stability_report(A310, COND, responses=False)
    blocks = document(data)
    assert blocks[0].text == "Dynamic stability report — Airbus A310"
    assert slugify("Airbus A310") == "airbus-a310" and slugify("  Mirage 2000-5 ") == (
        "mirage-2000-5"
    )


# ------------------------------------------------------------------- CLI
ARGS = ["report", A310, "-c", "V=250", "-c", "H=4000"]


def test_cli_report_default_out_dir_and_json_only(tmp_path, monkeypatch, capsys):
    deck = str(Path(A310).resolve())
    monkeypatch.chdir(tmp_path)
    assert main(["report", deck, "-c", "V=250", "-c", "H=4000", "--format", "json"]) == 0
    out = capsys.readouterr().out
    assert "Level 1" in out and "report-airbus-a310" in out
    files = sorted(p.name for p in (tmp_path / "report-airbus-a310").iterdir())
    assert files == ["report.json"]
    data = json.loads((tmp_path / "report-airbus-a310" / "report.json").read_text())
    assert data["flying_qualities"]["worst_level"] == 1


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--format", "pdf"], "--format: unknown format 'pdf'"),
        (["--format", "html,,md"], "--format: expected a comma-separated list"),
        (["--class", "V"], "--class: unknown airplane class 'V'; expected one of: I, II-L"),
        (["--category", "D"], "--category: unknown flight-phase category 'D'"),
        (["--set", "aero.Cm.alfa=0"], "did you mean 'alpha'"),
        (["-c", "Vx=3"], "unknown condition 'Vx'"),
    ],
)
def test_cli_report_bad_options_one_line_exit_2(extra, message, tmp_path, capsys):
    rc = main([*ARGS, "--out", str(tmp_path / "r"), *extra])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert message in err
    assert err.count("\n") == 1
    assert not (tmp_path / "r").exists()


def test_cli_report_bad_unit_in_condition(tmp_path, capsys):
    rc = main(["report", A310, "-c", "V=250", "-c", "H=4 furlong", "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert rc == 2 and "unknown unit 'furlong'" in err and err.count("\n") == 1


def test_eigenvalue_rows_show_each_conjugate_with_its_sign():
    md = render_markdown(stability_report(A310, COND, responses=False))
    rows = [line for line in md.splitlines() if line.startswith(("| 1 |", "| 2 |"))]
    assert rows[0].startswith("| 1 | -1.154 + 2.306j | Short period |")
    assert rows[1].startswith("| 2 | -1.154 − 2.306j | Short period |")


# ------------------------------------------- responses cut, warnings, figures, US units
F16 = "aircraft/f16.yaml"


@pytest.fixture(scope="module")
def f16_report(tmp_path_factory):
    """``symflight report aircraft/f16.yaml -c V=325ft/s -c H=30000ft`` (it exited 2 after
    raw CVODES output): run once, JSON and Markdown with the figures."""
    import contextlib
    import io

    out = tmp_path_factory.mktemp("f16")
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        rc = main(["report", F16, "-c", "V=325ft/s", "-c", "H=30000ft", "--out", str(out),
                   "--format", "json,md"])  # fmt: skip
    return rc, err.getvalue(), out


def test_f16_report_completes_with_the_cut_response_noted(f16_report):
    rc, err, out = f16_report
    assert rc == 0
    data = json.loads((out / "report.json").read_text())
    sims = {s["name"]: s for s in data["simulations"]}
    # the 6-DOF report has the longitudinal responses beside the lateral ones
    assert set(sims) == {"aileron", "rudder", "beta", "elevator", "alpha"}
    cut = sims["rudder"]["cut"]
    assert cut["reason"] == "alpha < -20 deg (limits.alpha)"
    assert cut["t"] == pytest.approx(34.03, abs=0.05)
    assert sims["rudder"]["planned_duration"] == 300.0 and sims["rudder"]["duration"] <= cut["t"]
    assert all(sims[n]["cut"] is None for n in ("aileron", "beta", "alpha"))
    line = f"Rudder step (held): left the model's validity at t = {cut['t']:.4g} s: {cut['reason']}"
    assert line in data["warnings"]
    assert f"symflight: warning: {line}; cut there\n" in err
    assert "Internal t" not in err and "mxstep" not in err and "CV_" not in err
    md = (out / "report.md").read_text()
    assert f"- Warning: {line}" in md and "cut at t = 34.03 s of 300 s" in md
    assert (out / "response_rudder.png").read_bytes()[:8] == PNG


def test_f16_report_shows_us_units_beside_si(f16_report):
    _, _, out = f16_report
    data = json.loads((out / "report.json").read_text())
    assert data["us_units"] is True
    md = (out / "report.md").read_text()
    assert "| Quantity | Value | Unit | US units |" in md
    assert "| True airspeed V | 99.06 | m/s | 325 ft/s |" in md
    assert "| Altitude H | 9144 | m | 30000 ft |" in md
    assert "V = 99.06 m/s (325 ft/s), H = 9144 m (30000 ft)" in md
    # an SI deck has no US column
    a310 = build_report(A310, COND, responses=False).data
    assert a310["us_units"] is False
    assert "US units" not in render_markdown(a310)


def test_relative_error_of_a_state_that_does_not_move_is_a_dash(written):
    report, _, _ = written
    data = json.loads(json.dumps(report.data, default=float))
    data["simulations"][0]["relative_difference"]["V"] = None
    row = next(
        line
        for line in render_markdown(data).splitlines()
        if line.startswith("| Response: ") or (line.startswith("| ") and "| V [m/s] |" in line)
    )
    assert row.rstrip().endswith("| — |")


def test_pole_map_zoom_holds_the_unstable_root_of_a_split_short_period():
    """F-16 at 502 ft/s, sea level: short period -1.911 and +0.103; the zoom (|λ| below a
    fifth of the fastest) drew neither; now it draws +0.103, the unstable root."""
    from symflight.report.figures import pole_map

    data = build_report(F16, {"V": "502 ft/s", "H": 0}, responses=False).data
    sp = next(m for m in data["modes"] if m["name"] == "short_period")
    assert sorted(e[0] for e in sp["eigenvalues"]) == pytest.approx([-1.9114, 0.10257], abs=1e-4)
    fig = pole_map(data)
    zoom = fig.axes[1]
    xs = [float(x) for c in zoom.collections for x, _ in c.get_offsets()]
    assert any(abs(x - 0.10257) < 1e-4 for x in xs)
    lo, hi = zoom.get_xlim()
    assert lo < 0.10257 < hi and not any(abs(x + 1.9114) < 1e-3 for x in xs)


def test_phasor_title_clears_the_90_degree_label(written):
    from symflight.report.figures import phasor_figure

    report, _, _ = written
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = phasor_figure(report.data, "short_period")
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    ax = fig.axes[0]
    label = next(t for t in ax.get_xticklabels() if t.get_text() == "90°")
    title = ax.title.get_window_extent(renderer)
    tick = label.get_window_extent(renderer)
    assert title.y0 > tick.y1 + 2  # pixels between them


def test_long_term_panel_overlaps_the_short_one(written):
    """It started at 2 × 15 s = 30 s, so 15–30 s was in neither panel; now at 0.8 × 15 s."""
    from symflight.report.figures import SLOW_START, response_figure

    report, _, _ = written
    sim = report.simulations["alpha"]
    fig = response_figure(sim, "A310", 15.0, report.op.model.spec)
    long_alpha = fig.axes[7]  # rows V, H, q, α; columns short, long
    starts = [float(line.get_xdata()[0]) for line in long_alpha.get_lines()[:2]]
    assert SLOW_START == 0.8 and starts == [pytest.approx(12.0, abs=0.06)] * 2
    assert long_alpha.get_xlim() == (0.0, 400.0)
