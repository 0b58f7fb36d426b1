"""The sensitivity Functions' disk cache: written once per model structure, loaded after,
the same numbers; a damaged, foreign or stale file is ignored and rebuilt, never a crash."""

from __future__ import annotations

import os
import subprocess
import sys
import zlib
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import symflight as sf
from symflight.analysis import native, sensitivity
from symflight.analysis import sensitivity_cache as S

AIRCRAFT = Path(__file__).resolve().parent.parent / "aircraft"


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A fresh cache folder and an empty in-process memo."""
    monkeypatch.setenv("SYMFLIGHT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(S, "STORE_FROM", 0)  # the A310's is small: stored all the same
    S._CACHE.clear()
    yield tmp_path / "cache" / "native"
    S._CACHE.clear()


@pytest.fixture(scope="module")
def point():
    model = sf.build_model(sf.load_deck(AIRCRAFT / "a310.yaml"))
    op = sf.trim(model, V=250.0, H=4000.0)
    problem = model.trim_problem(op.trim)
    z = sensitivity._unknown_values(op, problem.unknowns)
    c = np.array([op.condition[k] for k in problem.condition_names])
    cols = tuple(range(0, len(model.param_names), 3))
    return model, problem, z, c, cols


def _function(point, outputs=None):
    model, problem, _, _, cols = point
    return S.sensitivity_function(model, problem, model.state_names, cols, outputs)


def _values(point, fn):
    model, _, z, c, _ = point
    return [np.array(v) for v in fn(z, c, model.param_values)]


def _no_build(monkeypatch):
    monkeypatch.setattr(S, "_functions", lambda *a: pytest.fail("built again"))


def test_written_once_then_loaded_with_the_same_numbers(cache, point, monkeypatch):
    built = _values(point, _function(point))
    files = list(cache.glob("sensitivity-*.casadi"))
    assert len(files) == 1 and not list(cache.glob(".tmp-*"))
    assert S._sum_file(files[0]).exists()
    assert cache == native.cache_dir()  # beside the native libraries
    S._CACHE.clear()  # a new process: only the file is left
    _no_build(monkeypatch)
    loaded = _values(point, _function(point))
    assert len(loaded) == 7
    for a, b in zip(built, loaded, strict=True):
        np.testing.assert_array_equal(a, b)  # bit for bit


def test_outputs_subset_is_the_full_functions_rows(cache, point):
    model = point[0]
    full = _values(point, _function(point))
    k = model.output_names.index("n_alpha")
    sub = _values(point, _function(point, (k,)))
    assert sub[5].shape == (1, full[5].shape[1]) and sub[6].shape == (1, full[6].shape[1])
    np.testing.assert_allclose(sub[6][0], full[6][k], rtol=1e-13, atol=1e-300)
    np.testing.assert_allclose(sub[5][0], full[5][k], rtol=1e-13, atol=1e-300)
    np.testing.assert_array_equal(sub[4], full[4])  # dA/dp is not affected
    assert len(list(cache.glob("sensitivity-*.casadi"))) == 2  # one file per choice


def _damage(path: Path, how: str) -> None:
    blob = path.read_bytes()
    if how == "truncated":
        path.write_bytes(blob[: len(blob) // 2])
    elif how == "flipped":  # same length, a changed byte: only the CRC sees it
        i = len(blob) // 2
        blob = blob[:i] + (b"a" if blob[i : i + 1] != b"a" else b"b") + blob[i + 1 :]
        path.write_bytes(blob)
    elif how == "garbage":
        path.write_bytes(b"\x00\xff not a function")
    elif how == "empty":
        path.write_bytes(b"")
    elif how == "no_sum":
        S._sum_file(path).unlink()
    elif how == "foreign":  # a whole, valid file of another Function (other shapes)
        x, y, z = (ca.SX.sym(n, 2) for n in "xyz")
        ca.Function("f", [x, y, z], [x * y * z] * 7).save(str(path))
        other = path.read_bytes()
        S._sum_file(path).write_text(f"{S._FORMAT} {len(other)} {zlib.crc32(other)}\n")
    elif how == "old_format":
        S._sum_file(path).write_text(f"symflight-sensitivity-0 {len(blob)} {zlib.crc32(blob)}\n")


@pytest.mark.parametrize(
    "how", ["truncated", "flipped", "garbage", "empty", "no_sum", "foreign", "old_format"]
)
def test_a_damaged_file_is_ignored_and_rebuilt(cache, point, how):
    good = _values(point, _function(point))
    (path,) = cache.glob("sensitivity-*.casadi")
    _damage(path, how)
    S._CACHE.clear()
    again = _values(point, _function(point))  # rebuilt, no error
    for a, b in zip(good, again, strict=True):
        np.testing.assert_array_equal(a, b)
    S._CACHE.clear()
    assert S._load(path, S._shapes(*_key_args(point))) is not None  # written anew, whole


def _key_args(point):
    model, problem, _, _, cols = point
    return model, problem, model.state_names, cols, tuple(range(len(model.output_names)))


def test_the_key_follows_structure_choice_and_casadi(point, monkeypatch):
    model, problem, _, _, cols = point
    outs = tuple(range(len(model.output_names)))
    key = S._structure_key(model, problem, model.state_names, cols, outs)
    assert key == S._structure_key(model, problem, model.state_names, cols, outs)
    assert key != S._structure_key(model, problem, model.state_names, cols[1:], outs)
    assert key != S._structure_key(model, problem, model.state_names[:4], cols, outs)
    assert key != S._structure_key(model, problem, model.state_names, cols, outs[:2])
    six = sf.build_model(sf.load_deck(AIRCRAFT / "a310.yaml"), "six_dof")  # other equations
    sp = six.trim_problem()
    six_outs = tuple(range(len(six.output_names)))
    assert key != S._structure_key(six, sp, six.state_names, cols, six_outs)
    monkeypatch.setattr(ca, "__version__", "0.0.0")
    assert key != S._structure_key(model, problem, model.state_names, cols, outs)


def test_the_key_is_the_same_in_another_process(point):
    model, problem, _, _, cols = point
    outs = tuple(range(len(model.output_names)))
    here = S._structure_key(model, problem, model.state_names, cols, outs)
    code = (
        "import symflight as sf; from symflight.analysis import sensitivity_cache as S\n"
        f"m = sf.build_model(sf.load_deck({str(AIRCRAFT / 'a310.yaml')!r}))\n"
        f"p = m.trim_problem({problem.spec.name!r})\n"
        f"print(S._structure_key(m, p, m.state_names, {cols!r}, {outs!r}))\n"
    )
    there = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert there.returncode == 0, there.stderr
    assert there.stdout.strip() == here


def test_an_unwritable_cache_still_gives_the_function(tmp_path, point, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("SYMFLIGHT_CACHE_DIR", str(blocker))  # mkdir fails under it
    monkeypatch.setattr(S, "STORE_FROM", 0)
    S._CACHE.clear()
    try:
        values = _values(point, _function(point))
    finally:
        S._CACHE.clear()
    assert values[2].shape == (len(point[0].state_names),) * 2
    assert np.isfinite(values[2]).all()


def test_sensitivities_read_the_cache_in_a_new_process(cache, monkeypatch):
    """The report's path: the second run differentiates nothing, same rows."""
    deck = AIRCRAFT / "a310.yaml"
    code = (
        "import json, symflight as sf; from symflight.analysis.sensitivity import sensitivities\n"
        f"op = sf.trim(sf.build_model(sf.load_deck({str(deck)!r})), V=250, H=4000)\n"
        "s = sensitivities(op, outputs=())\n"
        "print(json.dumps([s.modes['short_period.wn'].tolist(), sorted(s.outputs)]))\n"
    )
    code = (
        "import symflight.analysis.sensitivity_cache as S; S.STORE_FROM = 0\n" + code
    )  # (a small deck)
    env = {"SYMFLIGHT_CACHE_DIR": str(cache.parent), "PATH": "/usr/bin:/bin"}
    first = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert first.returncode == 0, first.stderr
    (path,) = cache.glob("sensitivity-*.casadi")
    stamp = path.stat().st_ino  # (a file written again is a new one renamed into place)
    second = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert second.returncode == 0, second.stderr
    assert second.stdout == first.stdout
    assert path.stat().st_ino == stamp  # read, not written again
    assert '["n_alpha"]' in first.stdout  # the outputs the criteria read, only


def test_a_whole_file_with_another_checksum_is_not_read(cache, point):
    """The CRC decides, not CasADi (which reads some damaged files as another Function)."""
    _function(point)
    (path,) = cache.glob("sensitivity-*.casadi")
    shapes = S._shapes(*_key_args(point))
    assert S._load(path, shapes) is not None
    blob = path.read_bytes()
    S._sum_file(path).write_text(f"{S._FORMAT} {len(blob)} {zlib.crc32(blob) ^ 1}\n")
    assert S._load(path, shapes) is None
    S._sum_file(path).write_text(f"{S._FORMAT} {len(blob) + 1} {zlib.crc32(blob)}\n")
    assert S._load(path, shapes) is None


def test_only_the_most_recently_used_files_are_kept(cache, point, monkeypatch):
    model, problem, _, _, _ = point
    monkeypatch.setattr(S, "KEEP", 2)
    choices = [(0, 1), (2, 3), (4, 5)]

    def use(cols):
        S._CACHE.clear()
        S.sensitivity_function(model, problem, model.state_names, cols)
        outs = tuple(range(len(model.output_names)))
        return S._structure_key(model, problem, model.state_names, cols, outs)

    keys = [use(choices[0]), use(choices[1])]
    files = sorted(cache.glob("sensitivity-*.casadi"))
    for k, f in enumerate(sorted(files, key=lambda f: keys.index(f.stem))):
        os.utime(f, (1000.0 + k, 1000.0 + k))  # the first written is the older
    use(choices[0])  # read: now the most recently used
    keys.append(use(choices[2]))  # a third: the least recently used (choices[1]) goes
    left = {f.stem for f in cache.glob("sensitivity-*.casadi")}
    assert left == {keys[0], keys[2]}
    assert {f.name for f in cache.glob("*.sum")} == {f"{k}.casadi.sum" for k in left}


def test_a_small_model_is_not_stored(tmp_path, point, monkeypatch):
    monkeypatch.setenv("SYMFLIGHT_CACHE_DIR", str(tmp_path / "cache"))
    S._CACHE.clear()
    try:
        assert point[0].jacobians.n_nodes() < S.STORE_FROM
        values = _values(point, _function(point))
    finally:
        S._CACHE.clear()
    assert not (tmp_path / "cache").exists()
    n = len(point[0].state_names)
    assert np.isfinite(values[2]).all() and values[2].shape == (n, n)
