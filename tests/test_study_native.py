"""Native code for the study Functions (same numbers as CasADi's VM), and the fast labelling."""

from __future__ import annotations

import os
import pickle
import shutil
import subprocess

import casadi as ca
import numpy as np
import pytest
from test_study_batch import FIGURES, same, study

import symflight as sf
from symflight.analysis import modal, native
from symflight.analysis.linear import LinearModel
from symflight.analysis.modal import batch_modes
from symflight.analysis.modes import second_order
from symflight.analysis.native import Mapped
from symflight.study import compute

needs_cc = pytest.mark.skipif(native.compiler() is None, reason="no C compiler")


@pytest.fixture()
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SYMFLIGHT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("SYMFLIGHT_NATIVE", raising=False)
    native._FAILED.clear()
    return tmp_path / "cache" / "native"


def _function() -> ca.Function:
    x = ca.SX.sym("x", 3)
    p = ca.SX.sym("p", 2)
    rho = ca.if_else(
        x[0] < 11000,
        1.225 * (1 - 2.25577e-5 * x[0]) ** 4.2559,
        0.3639 * ca.exp(-(x[0] - 11000) / 6341.6),
    )
    y = ca.vertcat(0.5 * rho * x[1] ** 2 * p[0], ca.sin(x[2]) * p[1] / x[1], ca.atan2(x[2], p[0]))
    return ca.Function("demo", [x, p], [y, ca.densify(ca.jacobian(y, x))])


def _inputs(n: int = 1000):
    rng = np.random.default_rng(1)
    x = np.stack([rng.uniform(0, 20000, n), rng.uniform(50, 300, n), rng.uniform(-1, 1, n)], 1)
    p = np.stack([rng.uniform(100, 300, n), rng.uniform(0.1, 2, n)], 1)
    return x, p


@needs_cc
def test_native_equals_the_virtual_machine_and_is_cached(cache, monkeypatch):
    fn = _function()
    vm = Mapped(fn)
    nat = Mapped(fn, native=True)
    assert nat.native and not vm.native
    libs = list(cache.glob("demo-*.so"))
    assert len(libs) == 1 and not list(cache.glob(".build-*"))  # no build folder left
    x, p = _inputs(1000)  # 3 full blocks of 256 and a padded one
    for a, b in zip(vm(x, p), nat(x, p), strict=True):
        assert np.array_equal(a, b)  # bit for bit
    # a second process-level load uses the cached library: no compiler is run
    monkeypatch.setattr(subprocess, "run", lambda *a, **k: pytest.fail("compiled again"))
    monkeypatch.setattr(subprocess, "Popen", lambda *a, **k: pytest.fail("a program was run"))
    again = native.native(fn)
    assert again is not None and np.array_equal(
        np.array(again(x[0], p[0])[0]), np.array(fn(x[0], p[0])[0])
    )
    # pickling sends the symbolic Function and the choice; the receiver loads the cache
    back = pickle.loads(pickle.dumps(nat))
    assert back.native and np.array_equal(back(x, p)[0], vm(x, p)[0])


@needs_cc
def test_several_functions_share_one_library(cache):
    x = ca.SX.sym("x")
    fns = [_function(), ca.Function("twice", [x], [2 * x])]
    got = native.native_all(fns)
    assert [f.name() for f in got] == ["demo", "twice"]
    assert [p.name.split("-")[0] for p in cache.glob("*.so")] == ["demo+twice"]
    xs, ps = _inputs(300)
    assert np.array_equal(Mapped(fns[0], compiled=got[0])(xs, ps)[1], Mapped(fns[0])(xs, ps)[1])
    assert float(got[1](3.5)) == 7.0
    # the same name twice cannot share a C file: none is compiled
    assert native.native_all([fns[1], ca.Function("twice", [x], [3 * x])]) is None


@needs_cc
def test_a_changed_function_gets_its_own_library(cache):
    x = ca.SX.sym("x")
    native.native(ca.Function("f", [x], [2 * x]))
    native.native(ca.Function("f", [x], [3 * x]))
    assert len(list(cache.glob("f-*.so"))) == 2


@pytest.mark.parametrize("setting", ["off", "0", "no", "False"])
def test_native_can_be_turned_off(cache, monkeypatch, setting):
    monkeypatch.setenv("SYMFLIGHT_NATIVE", setting)
    assert native.native(_function()) is None
    m = Mapped(_function(), native=True)
    assert not m.native and m.run is m.fn
    assert not cache.exists()


@pytest.mark.parametrize("setting", ["auto", "ON", " yes ", "1", "true"])
def test_native_settings_that_allow_it(monkeypatch, setting):
    monkeypatch.setenv("SYMFLIGHT_NATIVE", setting)
    assert native.enabled()


def test_a_bad_native_setting_is_one_line_exit_2(tmp_path, monkeypatch, capsys):
    from symflight.cli import main
    from symflight.errors import UsageError

    monkeypatch.setenv("SYMFLIGHT_NATIVE", "of")
    with pytest.raises(UsageError) as info:
        native.enabled()
    message = (
        "SYMFLIGHT_NATIVE=of: expected one of auto, on, 1, yes, true, off, 0, no, false, found 'of'"
    )
    assert str(info.value) == message
    assert main(["study", str(tmp_path / "never-read.yaml")]) == 2
    assert capsys.readouterr().err.strip() == f"symflight: error: {message}"


def test_without_a_compiler_the_virtual_machine_is_used(cache, monkeypatch):
    monkeypatch.setenv("CC", "no-such-compiler-xyz")
    assert native.compiler() is None
    assert native.native(_function()) is None


@needs_cc
def test_a_failing_compiler_falls_back_and_is_not_retried(cache, monkeypatch):
    monkeypatch.setenv("CC", shutil.which("false"))
    fn = _function()
    assert native.native(fn) is None
    assert not list(cache.glob("*.so")) and not list(cache.glob(".build-*"))
    calls = []
    real = native._compile
    monkeypatch.setattr(native, "_compile", lambda *a: calls.append(a) or real(*a))
    assert native.native(fn) is None and calls == []  # remembered for this process


@needs_cc
def test_cc_may_carry_arguments(cache, monkeypatch):
    monkeypatch.setenv("CC", f"{shutil.which('cc') or shutil.which('gcc')} -w")
    assert native.compiler()[1:] == ["-w"]
    assert native.native(_function()) is not None


def test_the_key_names_the_machine_and_keeps_fused_multiply_add_off(monkeypatch):
    fn, cc = _function(), ["cc"]
    here = native._key([fn], cc)
    assert native._key([fn], cc) == here and here.startswith("demo-")
    monkeypatch.setattr(native.platform, "machine", lambda: "some-other-arch")
    assert native._key([fn], cc) != here
    assert "-ffp-contract=off" in native.FLAGS  # fused a*b+c would round differently


def test_the_key_names_the_compiler_file_without_running_it(tmp_path, monkeypatch):
    """The compiler is identified by the file it resolves to, its size and its time of
    modification: a compiler replaced (an upgrade) changes the key; nothing is run."""
    monkeypatch.setattr(subprocess, "Popen", lambda *a, **k: pytest.fail("a program was run"))
    exe = tmp_path / "bin" / "mycc"
    exe.parent.mkdir()
    exe.write_text("#!/bin/sh\n")
    exe.chmod(0o755)
    link = tmp_path / "bin" / "cc"
    link.symlink_to(exe)
    fn = _function()
    monkeypatch.setenv("PATH", str(exe.parent))
    monkeypatch.delenv("CC", raising=False)
    assert native.compiler() == [str(link)]
    first = native._key([fn], [str(link)])
    assert native._key([fn], [str(exe)]) == first  # the link and its target: one compiler
    assert native._key([fn], [str(link), "-w"]) != first  # (its arguments count)
    exe.write_text("#!/bin/sh\n# a newer version\n")
    os.utime(exe, ns=(1, 1))
    assert native._key([fn], [str(link)]) != first


@needs_cc
def test_a_damaged_library_in_a_read_only_cache_falls_back(cache, monkeypatch):
    fn = _function()
    native.native(fn)
    (lib,) = cache.glob("demo-*.so")
    lib.write_bytes(b"not a library")

    def refuse(self, missing_ok=False):
        raise PermissionError(f"read-only: {self}")

    monkeypatch.setattr(native.Path, "unlink", refuse)
    assert native.native(fn) is None and lib.exists()


@needs_cc
def test_build_folders_of_killed_builds_are_removed(cache):
    import os
    import time

    cache.mkdir(parents=True)
    old, new = cache / ".build-old", cache / ".build-new"
    old.mkdir()
    new.mkdir()
    t = time.time() - 2 * native._STALE
    os.utime(old, (t, t))
    native.native(_function())
    assert not old.exists() and new.exists()  # a build of another process may be running


@needs_cc
def test_only_cached_when_compiling_is_not_wanted(cache):
    fn = _function()
    assert native.native(fn, compile_missing=False) is None
    assert native.native(fn) is not None
    assert native.native(fn, compile_missing=False) is not None


@needs_cc
def test_a_damaged_library_is_rebuilt(cache):
    fn = _function()
    native.native(fn)
    (lib,) = cache.glob("demo-*.so")
    lib.write_bytes(b"not a library")
    assert native.native(fn) is None and not lib.exists()
    native._FAILED.clear()
    assert native.native(fn) is not None


@needs_cc
def test_study_columns_identical_with_and_without_native_code(cache, tmp_path, monkeypatch):

    body = """
        grid:
          V: {from: 90, to: 310, num: 30}
          H: [0, 6000, 11000]
        outputs: [trim, linear, modes, approximations, flying_qualities]
    """
    monkeypatch.setattr(compute, "NATIVE_FROM", 0)
    compute._CONTEXTS.clear()
    compute._SOLVERS.clear()
    _, ctx, fast = study(tmp_path, "a310.yaml", body)
    assert ctx.solver.native
    monkeypatch.setenv("SYMFLIGHT_NATIVE", "off")
    compute._CONTEXTS.clear()
    compute._SOLVERS.clear()
    _, ctx, slow = study(tmp_path, "a310.yaml", body, "t.yaml")
    assert not ctx.solver.native
    compute._CONTEXTS.clear()
    compute._SOLVERS.clear()
    assert (fast["status"] == "ok").sum() > 40
    for name, col in slow.items():
        if col.dtype == object:
            assert list(col) == list(fast[name]), name
        else:
            assert np.array_equal(col, fast[name], equal_nan=True), name


# ------------------------------------------------------------------ labelling
def _spectra(n: int, seed: int) -> np.ndarray:
    """Matrices with spectra like an airplane's (two complex pairs and a real root)."""
    rng = np.random.default_rng(seed)
    out = np.empty((n, 5, 5))
    for k in range(n):
        sp = complex(-rng.uniform(0.2, 3), rng.uniform(0.5, 4))
        ph = complex(rng.uniform(-0.05, 0.02), rng.uniform(0.02, 0.2))
        h = rng.uniform(-0.01, 0.01)
        D = np.zeros((5, 5))
        for i, lam in ((0, sp), (2, ph)):
            D[i : i + 2, i : i + 2] = [[lam.real, lam.imag], [-lam.imag, lam.real]]
        D[4, 4] = h
        T = np.eye(5) + 0.3 * rng.normal(size=(5, 5))
        out[k] = T @ D @ np.linalg.inv(T)
    return out


@pytest.mark.parametrize("kind", ["airplane-like", "random"])
def test_fast_and_greedy_labelling_agree_with_modes(kind):
    names = ("V", "gamma", "q", "alpha", "H")
    fam5 = sf.eom.get("longitudinal").families_for(names)
    rng = np.random.default_rng(2)
    A = (
        _spectra(300, 4)
        if kind == "airplane-like"
        else rng.normal(size=(300, 5, 5)) * rng.choice([0.01, 1, 10], size=(300, 1, 5))
    )
    lam, P = modal.eigen_participation(A)
    labels = modal.label(lam, P, names, fam5)
    order = labels.order
    specs = modal._specs(names, fam5)
    rows = np.arange(len(A))[:, None]
    plain, fast = modal._label_plain(
        lam[rows, order],
        P[rows[:, :, None], specs.states[:, None], order[:, None, :]],
        np.isfinite(P).all(axis=(1, 2)),
        order,
        specs,
    )
    greedy = modal._label_greedy(lam, P, order, specs)
    # both paths are exercised, and give the same labels where the fast one applies
    assert 0 < plain.sum() < len(A) if kind == "random" else plain.mean() > 0.5
    for a, b, c in zip(fast, greedy, labels[1:], strict=True):
        assert np.array_equal(a[plain], b[plain], equal_nan=True)
        assert np.array_equal(
            c, np.where(plain.reshape((-1,) + (1,) * (c.ndim - 1)), a, b), equal_nan=True
        )
    got = batch_modes(A, names, fam5)
    for k in range(len(A)):
        lin = LinearModel(A[k], np.zeros((5, 1)), names, ("u",), ("",) * 5, ("",), None)
        modes = {m.name: m for m in sf.modes(lin, fam5)}
        assert got["unlabelled"][k] == sum(1 for m in modes if m.startswith("mode_")), k
        for fam in (f.name for f in fam5):
            mode = modes.get(fam)
            assert got[f"{fam}.count"][k] == (0 if mode is None else len(mode.eigenvalues))
            if mode is not None:
                assert got[f"{fam}.e1"][k] == pytest.approx(mode.eigenvalues[0], rel=1e-13)
                if len(mode.eigenvalues) == 2:
                    assert got[f"{fam}.e2"][k] == pytest.approx(mode.eigenvalues[1], rel=1e-13)
                else:
                    assert np.isnan(got[f"{fam}.e2"][k])
                for fig in FIGURES:
                    assert same(getattr(mode, fig), got[f"{fam}.{fig}"][k], 1e-13), (k, fam, fig)
            # the study's figures are the single-mode function's, bit for bit
            roots = [got[f"{fam}.e1"][k], got[f"{fam}.e2"][k]][: got[f"{fam}.count"][k]]
            if roots:
                scalar = second_order(roots)
                for fig in FIGURES:
                    value = got[f"{fam}.{fig}"][k]
                    assert (scalar[fig] is None and np.isnan(value)) or scalar[fig] == value


@pytest.mark.parametrize("use_native", [False, pytest.param(True, marks=needs_cc)])
def test_threads_may_share_a_context(tmp_path, monkeypatch, use_native):
    """A Dask worker with several threads computes chunks of one cached context at once."""
    from concurrent.futures import ThreadPoolExecutor

    monkeypatch.setattr(compute, "NATIVE_FROM", 0 if use_native else 10**9)
    compute._CONTEXTS.clear()
    compute._SOLVERS.clear()
    plan, ctx, whole = study(
        tmp_path,
        "a310.yaml",
        """
        grid:
          V: {from: 100, to: 300, num: 40}
          H: [0, 4000, 8000, 10000]
        outputs: [trim, linear, modes, flying_qualities]
        chunk: 20
    """,
    )
    assert ctx.solver.native == use_native
    ranges = [plan.chunk_range(k) for k in range(plan.n_chunks)] * 3
    with ThreadPoolExecutor(4) as pool:
        parts = list(pool.map(lambda r: compute.compute_points(ctx, *r), ranges))
    for (start, stop), part in zip(ranges, parts, strict=True):
        for name in ("alpha", "A.q.alpha", "short_period.wn", "fq.level"):
            assert np.array_equal(part[name], whole[name][start:stop], equal_nan=True), name
    compute._CONTEXTS.clear()
    compute._SOLVERS.clear()


def test_forked_workers_after_an_in_process_study_do_not_hang(tmp_path):
    """The eigen thread pool of the parent is not inherited half-alive by forked workers."""
    import subprocess
    import sys
    import textwrap

    from conftest import ROOT

    path = tmp_path / "s.yaml"
    path.write_text(
        f"aircraft: {ROOT / 'aircraft' / 'a310.yaml'}\n"
        "grid: {V: {from: 120, to: 280, num: 30}, H: {from: 0, to: 8000, num: 30}}\n"
        "outputs: [trim, modes]\nchunk: 450\n"
    )
    script = textwrap.dedent(f"""
        import io
        from symflight.study import load_study, run_study
        plan = load_study({str(path)!r})
        run_study(plan, {str(tmp_path / "one")!r}, workers=1, stream=io.StringIO(), plots=False)
        s = run_study(plan, {str(tmp_path / "two")!r}, workers=2, stream=io.StringIO(),
                      plots=False)
        print(s.workers, s.converged)
    """)
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=180
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.split()[:2] == ["2", "processes"]
