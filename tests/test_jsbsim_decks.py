"""The imported JSBSim decks shipped in ``aircraft/jsbsim/`` (``scripts/import_jsbsim_decks.py``).

- Re-importing each from the installed jsbsim's data gives the committed file byte for byte,
  both by the command its header records and by the script (skipped without jsbsim, and
  with a reason when the installed jsbsim is not 1.3.3, whose data the decks were made from);
- each committed deck (no jsbsim needed) loads, trims at its acceptance condition (airliners
  FL300 M0.78, the f16 and F4N 10 000 ft 400 KCAS, geometric altitude) to rounding, in
  level flight whose forces balance, and its header holds no machine path or date;
- the golden files of ``tests/test_golden.py`` freeze every deck's trim and linearization
  there (A, B, eigenvalues, modes), the 737's and the f16's trim alone too, so a drift of
  the importer or of the core is caught.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import symflight as sf
from symflight.cli import main

ROOT = Path(__file__).resolve().parents[1]
DECKS = ROOT / "aircraft" / "jsbsim"
SCRIPT = ROOT / "scripts" / "import_jsbsim_decks.py"
GOLDEN = ROOT / "tests" / "golden"
#: the jsbsim package whose data the shipped decks were made from
JSBSIM_VERSION = "1.3.3"
FT = 0.3048
KT = 1852.0 / 3600.0
#: the acceptance conditions of issue 19 (SI; the altitude geometric, as the decks say)
AIRLINER = {"Mach": 0.78, "H": 30000 * FT}
FIGHTER = {"CAS": 400 * KT, "H": 10000 * FT}
CONDITIONS = {
    **{a: AIRLINER for a in ("737", "A320", "B747", "MD11", "787-8", "global5000")},
    **{a: FIGHTER for a in ("f16", "F4N")},
}
#: the golden files' condition arguments for these (tests/golden/regenerate.py)
GOLDEN_ARGS = {id(AIRLINER): ["Mach=0.78", "H=30000ft"], id(FIGHTER): ["CAS=400kt", "H=10000ft"]}
G0 = 9.80665  # the decks' gravity: standard (no environment.gravity)


def _jsbsim_1_3_3() -> None:
    jsbsim = pytest.importorskip("jsbsim")
    if jsbsim.__version__ != JSBSIM_VERSION:
        pytest.skip(
            f"jsbsim {jsbsim.__version__} is installed; the shipped decks are made from "
            f"{JSBSIM_VERSION}'s data"
        )


def test_the_shipped_decks_are_the_eight():
    assert sorted(p.name for p in DECKS.iterdir()) == sorted(f"{a}.yaml" for a in CONDITIONS)


@pytest.mark.parametrize("aircraft", sorted(CONDITIONS))
def test_reimporting_gives_the_same_file(aircraft, tmp_path, monkeypatch, capsys):
    """The command the header records, run from a repository root, writes the same bytes."""
    _jsbsim_1_3_3()
    committed = (DECKS / f"{aircraft}.yaml").read_bytes()
    out = f"aircraft/jsbsim/{aircraft}.yaml"
    assert f"by `symflight import-jsbsim {aircraft} --out {out}`".encode() in committed
    (tmp_path / "aircraft" / "jsbsim").mkdir(parents=True)
    monkeypatch.chdir(tmp_path)
    assert main(["import-jsbsim", aircraft, "--out", out, "--quiet"]) == 0
    assert capsys.readouterr().err == ""
    assert (tmp_path / out).read_bytes() == committed


def test_the_script_checks_and_writes(tmp_path):
    """``import_jsbsim_decks.py --check`` finds the committed decks up to date and a changed
    one stale (exit 1); without ``--check`` it rewrites only that one, to the same bytes."""
    _jsbsim_1_3_3()
    for deck in DECKS.iterdir():
        shutil.copyfile(deck, tmp_path / deck.name)
    changed = tmp_path / "737.yaml"
    changed.write_text(changed.read_text(encoding="utf-8").replace("94.7 ft", "94.8 ft"))
    run = [sys.executable, str(SCRIPT), "--out", str(tmp_path)]
    done = subprocess.run([*run, "--check"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 1, done.stderr
    lines = done.stdout.splitlines()
    assert len(lines) == 8 and "737: STALE (737.yaml)" in lines
    assert sum(line.endswith("up to date (" + line.split(":")[0] + ".yaml)") for line in lines) == 7
    done = subprocess.run([*run, "737", "f16"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == [f"737: wrote {changed}", "f16: unchanged"]
    assert changed.read_bytes() == (DECKS / "737.yaml").read_bytes()


@pytest.mark.parametrize("aircraft", sorted(CONDITIONS))
def test_the_header_has_no_machine_path_or_date(aircraft):
    text = (DECKS / f"{aircraft}.yaml").read_text(encoding="utf-8")
    header = [line for line in text.splitlines() if line.startswith("#")]
    assert header[0].startswith(f"# symflight deck imported from JSBSim aircraft '{aircraft}' (")
    assert f"(aircraft/{aircraft}/{aircraft}.xml)" in header[0]
    for line in header:
        assert not re.search(r"(^|[\s(`'])/|[A-Za-z]:\\|site-packages|/tmp", line), line
        assert not re.search(r"\b(19|20)\d\d-\d\d-\d\d\b|\d\d:\d\d:\d\d", line), line


@pytest.fixture(scope="module")
def trims() -> dict[str, tuple]:
    out = {}
    for aircraft, condition in CONDITIONS.items():
        deck = sf.load_deck(str(DECKS / f"{aircraft}.yaml"))
        out[aircraft] = (deck, sf.trim(sf.build_model(deck), condition))
    return out


@pytest.mark.parametrize("aircraft", sorted(CONDITIONS))
def test_each_deck_trims_at_its_acceptance_condition(aircraft, trims):
    """Level, wings-level flight at the condition: converged to rounding; lift and thrust
    carry the weight and the thrust the drag (β = φ = γ = 0, θ = α, α_F the thrust line's
    angle, 0 for every engine here): 1e-9 of the weight, which is JSBSim's total."""
    deck, op = trims[aircraft]
    condition = CONDITIONS[aircraft]
    assert op.converged and op.residual < 1e-10
    s, c, out = op.states, op.controls, op.outputs
    assert s["H"] == pytest.approx(condition["H"], rel=1e-15)
    for name, value in condition.items():
        if name != "H":
            assert out[name] == pytest.approx(value, rel=1e-12)
    assert (s["phi"], s["p"], s["q"], s["r"]) == (0.0, 0.0, 0.0, 0.0)
    # solved: the sideslip and the lateral surfaces of a symmetric aircraft, zero to rounding
    assert abs(s["beta"]) < 1e-12 and abs(c["aileron"]) < 1e-12 and abs(c["rudder"]) < 1e-12
    assert s["theta"] == pytest.approx(s["alpha"], abs=1e-15)
    assert 0.0 < c["throttle"] < 1.0 and abs(c["elevator"]) < math.radians(10.0)
    assert 0.0 < s["alpha"] < math.radians(8.0)
    # the weight the header states JSBSim totals (lb), in JSBSim's slugs (its slugtolb,
    # 32.174049, not g_n/ft = 32.1740486: inertia/mass-slugs), and the deck's mass in kg
    text = (DECKS / f"{aircraft}.yaml").read_text(encoding="utf-8")
    pounds = float(re.search(r"at their default contents = ([0-9.]+) lb", text).group(1))
    slug = 0.45359237 * G0 / FT
    assert deck.values["mass.m"] == pytest.approx(pounds / 32.174049 * slug, rel=1e-12)
    weight = deck.values["mass.m"] * G0
    thrust_angle = s["alpha"] + out["alpha_F"]
    lift_balance = out["L"] + out["T"] * math.sin(thrust_angle) - weight
    drag_balance = out["T"] * math.cos(thrust_angle) - out["D"]
    assert abs(lift_balance) < 1e-9 * weight and abs(drag_balance) < 1e-9 * weight


def test_the_goldens_freeze_every_deck():
    """Every deck's ``linearize --json`` at its condition, and the 737's and the f16's
    ``trim --json``, are golden files (tests/test_golden.py compares them to 1e-9)."""
    entries = json.loads((GOLDEN / "MANIFEST.json").read_text(encoding="utf-8"))["entries"]
    argvs = {tuple(e["argv"]): e["file"] for e in entries}
    for aircraft, condition in CONDITIONS.items():
        args = [w for a in GOLDEN_ARGS[id(condition)] for w in ("-c", a)]
        deck = f"aircraft/jsbsim/{aircraft}.yaml"
        commands = [("linearize", deck, *args, "--json")]
        if aircraft in ("737", "f16"):
            commands.append(("trim", deck, *args, "--json"))
        for command in commands:
            assert command in argvs, command
            golden = json.loads((GOLDEN / argvs[command]).read_text(encoding="utf-8"))
            assert golden["trim"]["converged"] is True
            assert golden["trim"]["residual"] < 1e-10
            if command[0] == "linearize":
                assert len(golden["eigenvalues"]) == 12


def test_the_shipped_737_envelope_study(tmp_path):
    """aircraft/studies/737_envelope.yaml runs; its points equal the single-point pipeline
    (trim, modes, and the MIL-F-8785C verdicts of Class III, Category B); the points without
    a trim are the slow corner high up, beyond the lift table's peak."""
    import pyarrow.parquet as pq

    from symflight.criteria import model_criteria, point_values, point_verdicts
    from symflight.study import load_study, run_study

    plan = load_study(str(ROOT / "aircraft" / "studies" / "737_envelope.yaml"))
    assert plan.n_points == 27 * 9
    run_study(plan, tmp_path / "out", workers=1, progress=False, plots=False)
    table = pq.read_table(tmp_path / "out" / "results.parquet").to_pydict()
    ok = [k for k, s in enumerate(table["status"]) if s == "ok"]
    assert len(ok) >= 200
    for k, status in enumerate(table["status"]):
        if status != "ok":  # slow and high: below 0.55 Mach and above 10 000 ft
            assert table["Mach"][k] < 0.55 and table["H"][k] > 10000 * FT, k
    model = sf.build_model(sf.load_deck(str(DECKS / "737.yaml")))
    criteria = model_criteria(model.spec)
    for k in ok[::13]:
        op = sf.trim(model, Mach=table["Mach"][k], H=table["H"][k])
        for name in ("alpha", "throttle", "elevator"):
            mine = op.states[name] if name in op.states else op.controls[name]
            assert table[name][k] == pytest.approx(mine, rel=1e-8), (k, name)
        modes = sf.modes(sf.linearize(op))
        by_name = {m.name: m for m in modes}
        for column in ("short_period.wn", "short_period.zeta", "dutch_roll.zeta", "phugoid.zeta"):
            family, figure = column.split(".")
            mode = by_name[family]
            value = mode.wn if figure == "wn" else mode.zeta
            assert table[column][k] == pytest.approx(value, rel=1e-7), (k, column)
        verdicts = point_verdicts(criteria, point_values(modes, op.outputs), "B", "III")
        for verdict in verdicts:
            if verdict["level"] is not None:
                assert table[f"fq.{verdict['criterion']}"][k] == verdict["level"], (k, verdict)
        assert table["fq.level"][k] == max(v["level"] for v in verdicts if v["level"])


def test_the_report_of_an_imported_deck():
    """The report of the imported 737: the headline and figure titles name a held control
    only when it is set away from the deck's value (the trim table lists them all, by their
    names as written); the sensitivity figures' left margin holds the longest deck path."""
    from symflight.report import build_report
    from symflight.report.charts import sensitivity_figure, sensitivity_levels_figure
    from symflight.report.content import condition_text
    from symflight.report.markdown import render_markdown
    from symflight.report.plotting import label_inches

    deck = str(DECKS / "737.yaml")
    report = build_report(deck, AIRLINER, responses=False)
    data = report.data
    assert data["held_controls"] == {
        "flap_pos_norm": 0.0,
        "speedbrake_pos_norm": 0.0,
        "spoiler_pos_norm": 0.0,
        "gear_pos_norm": 0.0,
        "h_b_mac": 10.0,
    }
    assert condition_text(data) == "V = 236.519 m/s (775.98 ft/s), H = 9144 m (30000 ft)"
    text = render_markdown(data)
    for name in data["held_controls"]:
        assert f"| {name} (held control) |" in text
    flaps = build_report(deck, {**AIRLINER, "flap_pos_norm": 0.1}, responses=False).data
    assert condition_text(flaps).endswith(", H = 9144 m (30000 ft), flap_pos_norm = 10 %")
    for figure, default in ((sensitivity_figure, 2.4), (sensitivity_levels_figure, 2.3)):
        fig = figure(data)
        labels = [t.get_text() for ax in fig.axes for t in ax.get_yticklabels()]
        assert any("aero.functions.kCLge.terms.table.table.scale" in t for t in labels)
        left = fig.subplotpars.left * fig.get_figwidth()
        assert left == pytest.approx(label_inches(labels, 8), rel=1e-12) and left > default
