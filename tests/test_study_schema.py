"""The study file: shipped studies, point enumeration, samples, and one-line errors."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest

from symflight.errors import DeckError, StudyError
from symflight.study import load_study
from symflight.study.columns import column_units


def write(tmp_path, text: str, name: str = "s.yaml"):
    head, _, body = text.partition("\n")
    path = tmp_path / name
    path.write_text(head + "\n" + textwrap.dedent(body).lstrip())
    return path


A310 = "aircraft: {root}/aircraft/a310.yaml\n"


@pytest.fixture
def root():
    from conftest import ROOT

    return ROOT


def test_shipped_studies_load():
    plan = load_study("aircraft/studies/a310_envelope.yaml")
    assert plan.deck.name == "Airbus A310"
    assert [a.name for a in plan.axes] == ["V", "H"]
    assert plan.axes[1].values.tolist() == [0, 2000, 4000, 6000, 8000, 10000]
    assert plan.n_points == 101 * 6
    plan = load_study("aircraft/studies/mirage_height_mode.yaml")
    assert plan.axes[1].values.tolist() == [0, 3000, 6000, 9000, 11000, 12000, 15000]
    assert plan.deck.name == "Mirage"


def test_grid_units_cases_and_enumeration(tmp_path, root):
    path = write(
        tmp_path,
        A310.format(root=root)
        + """
        set: {aero.Cm.alphadot: 0}
        grid:
          V: {from: 400 kt, to: 500 kt, num: 3}
          mass.m: [100 t, 120000]
        cases:
          - {name: low, H: 1000 ft}
          - {name: high, H: 9 km, gamma: 2 deg}
        outputs: [trim, linear]
    """,
    )
    plan = load_study(path)
    assert plan.deck["aero.Cm.alphadot"] == 0.0
    assert np.allclose(plan.axes[0].values, np.array([400, 450, 500]) * 1852 / 3600)
    assert plan.axes[1].values.tolist() == [100000.0, 120000.0]
    assert plan.n_points == 3 * 2 * 2
    assert plan.param_inputs == ("mass.m",)
    from symflight import build_model

    model = build_model(plan.deck)
    pts = plan.points(0, plan.n_points, model.param_names, model.param_values)
    cond, params = pts["condition"], pts["params"]
    j = model.param_names.index("mass.m")
    # C order: the last axis (mass.m) fastest, then V, then the case
    assert params[:4, j].tolist() == [100000.0, 120000.0, 100000.0, 120000.0]
    assert np.allclose(cond[:6, 1], 1000 * 0.3048) and np.allclose(cond[6:, 1], 9000)
    assert np.allclose(cond[:6, 2], 0) and np.allclose(cond[6:, 2], math.radians(2))
    # chunked enumeration equals the whole
    part = plan.points(5, 9, model.param_names, model.param_values)
    assert np.array_equal(part["condition"], cond[5:9])
    units = column_units(plan)
    assert units["V"] == "m/s" and units["mass.m"] == "kg" and units["case"] == "-"
    assert units["A.V.gamma"] == "m/s/(rad s)" and "B.q.elevator" in units


def test_samples_are_seeded(tmp_path, root):
    text = (
        A310.format(root=root)
        + """
        grid: {{V: [200, 250], H: [3000]}}
        samples:
          num: 50
          seed: {seed}
          vary:
            aero.Cm.alpha: {{dist: normal, rel: 10 %}}
            aero.CL.alpha: {{dist: uniform, low: 4.5, high: 5.5}}
            mass.m: {{dist: normal, mean: 110 t, std: 5 t}}
    """
    )
    a = load_study(write(tmp_path, text.format(root=root, seed=7), "a.yaml"))
    b = load_study(write(tmp_path, text.format(root=root, seed=7), "b.yaml"))
    c = load_study(write(tmp_path, text.format(root=root, seed=8), "c.yaml"))
    assert a.n_points == 100
    assert np.array_equal(a.samples, b.samples) and not np.array_equal(a.samples, c.samples)
    assert a.fingerprint() == b.fingerprint() != c.fingerprint()
    cm = a.samples[:, 0]
    assert abs(cm.mean() + 1.246) < 0.06 and 0.05 < cm.std() < 0.2
    assert (a.samples[:, 1] >= 4.5).all() and (a.samples[:, 1] <= 5.5).all()
    assert abs(a.samples[:, 2].mean() - 110000) < 3000


def test_aircraft_is_relative_to_the_study(tmp_path):
    plan = load_study("aircraft/studies/a310_envelope.yaml")
    assert plan.deck.source.endswith("aircraft/a310.yaml")


BAD = [
    (
        "grid: {V: {from: 100, to: 300, num: abc}, H: [0]}",
        "s.yaml:2 grid.V.num: expected a whole number, found 'abc'",
    ),
    (
        "grid: {V: [100, 200 furlong], H: [0]}",
        "s.yaml:2 grid.V[1]: expected a speed (a number in m/s or e.g. '486 kt'), found unknown unit",
    ),
    ("grid: {V: [100], H: [1 kg]}", "s.yaml:2 grid.H[0]: expected a length"),
    (
        "grid: {V: [100], Hh: [1]}",
        "s.yaml:2 grid.Hh: unknown condition or deck path; did you mean 'H'?",
    ),
    (
        "grid: {V: [100], aero.Cm.alfa: [1]}",
        "grid.aero.Cm.alfa: unknown condition or deck path; did you mean 'aero.Cm.alpha'?",
    ),
    (
        "grid: {V: [100], H: [0]}\nouputs: [trim]",
        "s.yaml:3 ouputs: unknown key; did you mean 'outputs'?",
    ),
    (
        "grid: {V: [100], H: [0]}\noutputs: [trim, mode]",
        "s.yaml:3 outputs[1]: expected one of 'trim', 'linear', 'modes'",
    ),
    ("grid: {V: [100]}", "grid: missing flight condition 'H'"),
    ("grid: {V: [-100], H: [0]}", "grid.V[0]: expected a positive airspeed V, found -100 m/s"),
    ("grid: {V: {from: 100, to: 300}, H: [0]}", "grid.V: expected exactly one of 'num' and 'step'"),
    ("grid: {V: {from: 100, to: 300, step: -5}, H: [0]}", "grid.V.step: expected a step from"),
    ("grid: {V: [100, 100], H: [0]}", "grid.V: expected distinct values"),
    ("set: {mass.mm: 3}\ngrid: {V: [100], H: [0]}", "s.yaml:2 set.mass.mm: unknown key"),
    (
        "set: {mass.m: -3}\ngrid: {V: [100], H: [0]}",
        "s.yaml:2 set.mass.m: expected a positive mass",
    ),
    (
        "grid: {V: [100], H: [0]}\ncases: [{mass.m: 1 t, V: 3}]",
        "cases[0].V: given in both grid and cases",
    ),
    ("grid: {V: [100], H: [0]}\nstates: [V, gama]", "s.yaml:3 states[1]: unknown state 'gama'"),
    (
        "grid: {V: [100], H: [0]}\nplots: [{y: short_period.wm, x: V}]",
        "s.yaml:3 plots[0].y: unknown column 'short_period.wm'; did you mean 'short_period.wn'?",
    ),
    (
        "grid: {V: [100], H: [0]}\nplots: [{y: short_period.wn, x: V, xunit: ft}]",
        "plots[0].xunit: expected a unit for V [m/s]",
    ),
    (
        "grid: {V: [100], H: [0]}\nsamples: {num: 3, vary: {aero.Cm.q: {dist: normal}}}",
        "samples.vary.aero.Cm.q: a normal distribution takes exactly one of 'std' and 'rel'",
    ),
    (
        "grid: {V: [100], H: [0]}\nsamples: {num: 3, vary: {aero.Cm.q: {dist: gauss, std: 1}}}",
        "samples.vary.aero.Cm.q.dist: expected one of 'normal', 'uniform'",
    ),
    ("grid: {V: [100], H: [0]}\nchunk: 0", "chunk: expected a whole number >= 1, found 0"),
    (
        "grid: {V: [100], H: [0]}\nflying_qualities: {class: V}",
        "flying_qualities.class: expected one of",
    ),
]


@pytest.mark.parametrize(("body", "message"), BAD)
def test_bad_study_files(tmp_path, root, body, message):
    path = write(tmp_path, A310.format(root=root) + body)
    with pytest.raises(StudyError) as err:
        load_study(path)
    assert message in str(err.value), str(err.value)
    assert "\n" not in str(err.value)


def test_missing_deck_and_bad_deck(tmp_path):
    path = write(tmp_path, "aircraft: nowhere.yaml\ngrid: {V: [1], H: [1]}\n")
    with pytest.raises(StudyError, match=r"s.yaml:1 aircraft: deck not found: 'nowhere.yaml'"):
        load_study(path)
    (tmp_path / "bad.yaml").write_text("name: x\n")
    path = write(tmp_path, "aircraft: bad.yaml\ngrid: {V: [1], H: [1]}\n")
    with pytest.raises(DeckError, match="bad.yaml"):
        load_study(path)


def test_plan_pickles():
    import pickle

    plan = load_study("aircraft/studies/a310_envelope.yaml")
    again = pickle.loads(pickle.dumps(plan))
    assert again.fingerprint() == plan.fingerprint()
