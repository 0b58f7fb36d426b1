"""The report's "Control laws" section (issue 20, item 3): only for decks flown with their
laws; the laws, open- and closed-loop modes side by side, each law's margins (from
``law_loops``) and its Nichols chart.  Reports of decks without laws have no such key."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import symflight as sf
from symflight.analysis.loops import law_loops
from symflight.io.deck import load_deck
from symflight.report import build_report, write_report
from symflight.report.content import Heading, Table, document

ROOT = Path(__file__).resolve().parents[1]
F16_SAS = ROOT / "aircraft" / "f16_sas.yaml"
CONDITION = {"V": "502 ft/s", "H": 0}


@pytest.fixture(scope="module")
def report():
    return build_report(F16_SAS, CONDITION, responses=False)


def test_the_section_holds_the_laws_modes_and_margins(report):
    section = report.data["control_laws"]
    assert [(law["name"], law["from"], law["to"]) for law in section["laws"]] == [
        ("pitch_damper", "q", "elevator"),
        ("alpha_feedback", "alpha", "elevator"),
        ("yaw_damper", "r", "rudder"),
    ]
    assert section["laws"][2]["blocks"] == ["washout 1.0 s", "gain 0.5 s"]
    assert [a["control"] for a in section["actuators"]] == ["elevator", "aileron", "rudder"]
    # the bare airframe: the F-16's short period splits into -1.911 and +0.103 1/s
    opened = {m["name"]: m for m in section["open_loop_modes"]}
    bare = sf.linearize(sf.trim(sf.build_model(load_deck(F16_SAS), laws=False), V="502 ft/s", H=0))
    ev = np.sort(np.linalg.eigvals(bare.A).real)
    sp = sorted(e[0] for e in opened["short_period"]["eigenvalues"])
    assert sp == pytest.approx([-1.911, 0.1026], abs=5e-4)
    for root in sp:
        assert np.min(np.abs(ev - root)) <= 1e-9
    closed = {m["name"]: m for m in section["closed_loop_modes"]}
    assert (
        closed["short_period"]["zeta"]
        == report.data["modes"][[m["name"] for m in report.data["modes"]].index("short_period")][
            "zeta"
        ]
    )
    assert closed["short_period"]["eigenvalues"][0][1] != 0  # augmented: a stable pair
    # the margins are law_loops' at the same point
    loops = law_loops(report.op)
    for mine, loop in zip(section["loops"], loops, strict=True):
        assert mine["law"] == loop.law
        assert mine["margins"]["delay_margin"] == loop.margins.delay_margin
        assert mine["margins"]["gain_crossovers"] == list(loop.margins.gain_crossovers)


def test_the_document_shows_the_section(report):
    blocks = document({**report.data, "figures": []})
    headings = [b.text for b in blocks if isinstance(b, Heading)]
    assert "8. Control laws" in headings
    at = headings.index("8. Control laws")
    assert headings[at + 1 : at + 3] == ["Open- and closed-loop modes", "Loop margins"]
    tables = [b for b in blocks if isinstance(b, Table)]
    margins = next(t for t in tables if t.header[0] == "Loop")
    alpha = next(r for r in margins.rows if r[0].startswith("alpha_feedback"))
    m = next(lp for lp in report.data["control_laws"]["loops"] if lp["law"] == "alpha_feedback")
    assert alpha[1] == f"{20 * np.log10(m['margins']['gain_margin']):.4g} dB at 12.09"
    modes = next(t for t in tables if t.header[:2] == ("Mode", "Open loop λ [1/s]"))
    sp = next(r for r in modes.rows if r[0] == "Short period")
    assert sp[1] == "-1.911, 0.1026" and sp[2] == "–"


def test_a_report_without_laws_has_no_section():
    data = build_report(ROOT / "aircraft" / "a310.yaml", {"V": 250, "H": 4000}, responses=False)
    assert "control_laws" not in data.data
    assert all(getattr(b, "text", "") != "8. Control laws" for b in document(data.data))


def test_the_written_report_has_a_nichols_chart_per_law(report, tmp_path):
    written = write_report(report, tmp_path, ("html", "md"))
    for law in ("pitch_damper", "alpha_feedback", "yaw_damper"):
        assert written[f"nichols_{law}"].read_bytes()[:4] == b"\x89PNG"
    md = written["md"].read_text()
    assert "## 8. Control laws" in md and "(nichols_pitch_damper.png)" in md
    assert "8. Control laws" in written["html"].read_text()
