"""Control-law loops broken at their controls (issue 20, item 4): L = −K·G.

Checked independently: the closed loop of L (unity negative feedback) has the closed-loop
model's eigenvalues; on a hand-built pitch damper (A310 6-DOF, q → gain → lag → elevator)
L equals −K(jω)·G(jω) with G from the bare airframe's Jacobians and K written here; the
margins agree with python-control's ``stability_margins`` on the same L; the command's
JSON and its one-line errors.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import symflight as sf
from symflight.analysis.loops import law_loops
from symflight.errors import DeckError, UsageError
from symflight.io.deck import load_deck, load_deck_text

ROOT = Path(__file__).resolve().parents[1]
A310 = ROOT / "aircraft" / "a310.yaml"
F16_SAS = ROOT / "aircraft" / "f16_sas.yaml"

PITCH = """
control_laws:
  pitch_damper:
    from: q
    blocks: [{gain: 0.3 s}, {actuator: {tau: 0.05 s}}]
    to: elevator
"""


@pytest.fixture(scope="module")
def a310_pitch():
    deck = load_deck_text(A310.read_text().rstrip("\n") + "\n" + PITCH, "pitch.yaml")
    model = sf.build_model(deck, "six_dof")
    return sf.trim(model, V=250, H=4000)


@pytest.fixture(scope="module")
def f16_sas():
    return sf.trim(sf.build_model(load_deck(F16_SAS)), V="502 ft/s", H=0)


def test_a310_pitch_damper_is_minus_k_g_from_the_bare_airframe(a310_pitch):
    op = a310_pitch
    (loop,) = law_loops(op)
    assert (loop.law, loop.control, loop.signal) == ("pitch_damper", "elevator", "q")
    bare = sf.build_model(op.model.deck, "six_dof", laws=False)
    n = len(bare.state_names)
    # (q = 0 in level flight: the law's output and its lag's state are 0, surface = pilot)
    assert abs(op.states["q"]) < 1e-12 and abs(op.x[n]) < 1e-12
    A0, B0 = (np.asarray(v) for v in bare.jacobians(op.x[:n], op.u, bare.param_values))
    b = B0[:, list(bare.control_names).index("elevator")]
    c = np.eye(n)[list(bare.state_names).index("q")]
    omega = np.logspace(-3, 3, 200)
    G = np.array([c @ np.linalg.solve(1j * w * np.eye(n) - A0, b) for w in omega])
    K = 0.3 / (0.05 * 1j * omega + 1)
    L_ref = -K * G
    L = np.array([(loop.C @ np.linalg.solve(1j * w * np.eye(len(loop.A)) - loop.A, loop.B))[0, 0]
                  + loop.D[0, 0] for w in omega])  # fmt: skip
    assert np.max(np.abs(L - L_ref) / np.abs(L_ref)) <= 1e-10
    # the response the loop carries is the same L, on its grid
    Lg = (
        -0.3
        / (0.05j * loop.omega + 1)
        * np.array([c @ np.linalg.solve(1j * w * np.eye(n) - A0, b) for w in loop.omega])
    )
    assert np.max(np.abs(loop.response - Lg) / np.abs(Lg)) <= 1e-10


@pytest.mark.parametrize(("which", "count"), [("a310", 2), ("f16", 4)])
def test_every_gain_crossover_is_found(which, count, a310_pitch, f16_sas):
    """The pitch damper's crossings of |L| = 1 against the sign changes of |L| − 1 on a
    dense grid of L(jω) evaluated here (the F-16's: four, around the phugoid and the short
    period)."""
    op = a310_pitch if which == "a310" else f16_sas
    (loop,) = law_loops(op, "pitch_damper")
    m = loop.margins
    omega = np.logspace(-4, 3, 20000)
    n = len(loop.A)
    L = np.array([(loop.C @ np.linalg.solve(1j * w * np.eye(n) - loop.A, loop.B))[0, 0]
                  for w in omega])  # fmt: skip
    changes = np.flatnonzero(np.diff(np.sign(np.abs(L) - 1)))
    assert len(m.gain_crossovers) == len(changes) == count
    for w, k in zip(m.gain_crossovers, changes, strict=True):
        assert omega[k] <= w <= omega[k + 1]
        assert abs(abs(loop.transfer_function(1j * w)) - 1) <= 1e-9
    assert m.gain_crossover in m.gain_crossovers


def _closed(loop):
    return loop.A - loop.B @ loop.C / (1 + loop.D[0, 0])


@pytest.mark.parametrize("which", ["a310", "f16"])
def test_the_closed_loop_of_l_is_the_closed_loop_model(which, a310_pitch, f16_sas):
    op = a310_pitch if which == "a310" else f16_sas
    lin = sf.linearize(op)
    ev = np.sort_complex(np.linalg.eigvals(lin.A))
    scale = max(1.0, np.max(np.abs(ev)))
    loops = law_loops(op)
    assert [lp.law for lp in loops] == [k[0] for k in op.model.deck.laws[0]]
    for loop in loops:
        assert np.max(np.abs(_closed(loop) - lin.A)) <= 1e-12 * np.max(np.abs(lin.A))
        mine = np.sort_complex(np.linalg.eigvals(_closed(loop)))
        assert np.max(np.abs(mine - ev)) <= 1e-9 * scale
        # the margins' closed loop (minimal realisation): a subset of the model's roots
        for z in loop.margins.closed_loop_poles:
            assert np.min(np.abs(ev - z)) <= 1e-7 * max(1.0, abs(z))


def test_f16_pitch_damper_with_the_alpha_loop_closed_is_minus_k_g(f16_sas):
    """The pitch damper on the F-16 SAS: K = 0.3 s, G from the elevator command (the
    actuator's input) to q with alpha_feedback and the yaw damper closed — built here from
    the closed-loop model's own A with the pitch damper's contribution taken out."""
    op = f16_sas
    lin = sf.linearize(op)
    names = list(lin.state_names)
    j = list(lin.input_names).index("elevator")
    b = lin.B[:, j]  # the pilot's elevator command enters the actuator: ẋ_act = (u − x)/τ
    q = names.index("q")
    # the pitch damper adds 0.3·q to the actuator's input: its column in A is b·0.3 at q
    A_without = lin.A - 0.3 * np.outer(b, np.eye(len(names))[q])
    omega = np.logspace(-2, 2, 100)
    G = np.array([np.linalg.solve(1j * w * np.eye(len(names)) - A_without, b)[q] for w in omega])
    (loop,) = law_loops(op, "pitch_damper", omega)
    assert np.max(np.abs(loop.response + 0.3 * G) / np.abs(0.3 * G)) <= 1e-9


def test_margins_agree_with_python_control(f16_sas):
    control = pytest.importorskip("control")
    for loop in law_loops(f16_sas):
        sys_ = control.ss(loop.A, loop.B, loop.C, loop.D)
        gm, pm, _, wpc, wgc, _ = control.stability_margins(sys_, returnall=True)
        m = loop.margins
        assert sorted(np.asarray(wgc)[np.isfinite(wgc)]) == pytest.approx(
            list(m.gain_crossovers), rel=1e-6
        )
        # (python-control also reports asymptotic phase crossings where |L| < 1e-6)
        phase = [
            w for w, g in zip(wpc, gm, strict=True) if np.isfinite(w) and w > 0 and 0 < g < 1e6
        ]
        assert sorted(phase) == pytest.approx(list(m.phase_crossovers), rel=1e-6)
        pms = {round(float(w), 6): float(p) for w, p in zip(wgc, pm, strict=True)}
        for w, p in zip(m.gain_crossovers, m.phase_margins, strict=True):
            theirs = pms[min(pms, key=lambda k: abs(k - w))]
            assert (p - theirs + 180) % 360 - 180 == pytest.approx(0.0, abs=1e-5)


def test_unknown_law_and_a_deck_without_laws(f16_sas):
    with pytest.raises(UsageError, match="unknown law 'pitch'"):
        law_loops(f16_sas, "pitch")
    op = sf.trim(sf.build_model(load_deck(ROOT / "aircraft" / "f16.yaml")), V="502 ft/s", H=0)
    with pytest.raises(DeckError, match="control_laws"):
        law_loops(op)


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "symflight", *args], capture_output=True, text=True, cwd=ROOT
    )


def test_cli_loops_json(tmp_path):
    out = _run("loops", str(F16_SAS), "-c", "V=502ft/s", "-c", "H=0", "--law",
               "pitch_damper,yaw_damper", "--json", "--out", str(tmp_path))  # fmt: skip
    assert out.returncode == 0, out.stderr
    record = json.loads(out.stdout)
    assert [lp["law"] for lp in record["loops"]] == ["pitch_damper", "yaw_damper"]
    assert record["closed_loop_stable"] is True
    pitch = record["loops"][0]
    assert (pitch["control"], pitch["signal"]) == ("elevator", "q")
    m = pitch["margins"]
    assert len(m["gain_crossovers"]) == len(m["phase_margins_deg"]) >= 1
    assert m["gain_crossover"] in m["gain_crossovers"]
    assert 0 < m["disk_margin"] and m["stable"] is True
    op = sf.trim(sf.build_model(load_deck(F16_SAS)), V="502 ft/s", H=0)
    (loop,) = law_loops(op, "pitch_damper")
    assert m["delay_margin"] == pytest.approx(loop.margins.delay_margin, rel=1e-12)
    assert len(pitch["omega"]) == len(pitch["magnitude_db"]) == len(pitch["phase_deg"])
    for path in pitch["plots"].values():
        assert Path(path).stat().st_size > 10_000


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("aircraft/f16.yaml",), "f16.yaml control_laws: missing"),
        (("aircraft/f16_sas.yaml", "--law", "nope"), "--law nope: unknown law 'nope'"),
        (("aircraft/f16_sas.yaml", "--open-loop"), "--open-loop: expected the control laws"),
        (("aircraft/f16_sas.yaml", "--omega", "1:0.1"), "--omega 1:0.1: expected LOW < HIGH"),
    ],
)
def test_cli_loops_errors_are_one_line(tmp_path, args, message):
    out = _run("loops", args[0], "-c", "V=502ft/s", "-c", "H=0", *args[1:], "--out", str(tmp_path))
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and message in out.stderr
    assert "Traceback" not in out.stderr


SCHEDULED = """    from: q
    blocks:
      - gain: {table: {over: Mach, breakpoints: [0.2, 0.5, 0.8], data: [0.5 s, 0.3 s, 0.1 s]}}"""


def test_a_scheduled_gain_in_a_turn_is_exact():
    """In a 30° banked turn q ≠ 0, so the scheduled pitch damper's output moves with Mach
    too (q·∂K/∂Mach): L = −K·G must carry that slope.  G·K is built here from the
    closed-loop A with the law's whole row taken out (its exact C over the states, from
    ``linearize(outputs=...)``) and put back as the loop: −C_law (sI − A + b C_law)⁻¹ b."""
    text = F16_SAS.read_text()
    fixed = "    from: q\n    blocks: [{gain: 0.3 s}]"
    deck = load_deck_text(text.replace(fixed, SCHEDULED), "scheduled.yaml")
    op = sf.trim(sf.build_model(deck), V="600 ft/s", H=0, phi="30 deg")
    assert abs(op.states["q"]) > 1e-3
    lin = sf.linearize(op, outputs=["pitch_damper"])
    b = lin.B[:, list(lin.input_names).index("elevator")]
    c = lin.C[0]
    assert abs(c[lin.state_names.index("V")]) > 1e-6  # (the schedule's slope, through Mach)
    A_without = lin.A - np.outer(b, c)
    omega = np.logspace(-2, 2, 60)
    n = len(b)
    L_ref = np.array([-c @ np.linalg.solve(1j * w * np.eye(n) - A_without, b) for w in omega])
    (loop,) = law_loops(op, "pitch_damper", omega)
    assert np.max(np.abs(loop.response - L_ref) / np.abs(L_ref)) <= 1e-9
    closed = loop.A - loop.B @ loop.C / (1 + loop.D[0, 0])
    assert np.max(np.abs(closed - lin.A)) <= 1e-12 * np.max(np.abs(lin.A))
