"""Every input ends in exit status 0, 1 or 2, in bounded time, with one line on error.

One test (or one parametrized case) per item of issue 9 that this covers: the bounds on
what a file can make the program do (size, characters, nesting, aliases, integers, echoed
values), the study's limits (points and memory before allocating, seeds, plots checked
before computing), output folders (unwritable, locked while written, old plots
removed), workers that die with their parent, the Dask scheduler address and timeout,
CasADi's messages, and the rough edges (``--mat``, ``--help``, the report header, the
golden file's deck path, ``.gitignore``, the summary's workers and rates).
"""

from __future__ import annotations

import io
import json
import os
import re
import signal
import subprocess
import sys
import textwrap
import time
import warnings
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from symflight.cli import build_parser, main
from symflight.errors import DeckError, UsageError, one_line, shown
from symflight.io.units import QuantityError, parse_quantity

ROOT = Path(__file__).resolve().parents[1]
A310 = ROOT / "aircraft" / "a310.yaml"
COND = ["-c", "V=250", "-c", "H=4000"]


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def one_error_line(err: str) -> str:
    """The one line of an error on stderr (asserting it is one, without a traceback)."""
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    return lines[0]


def deck_text(old: str = "", new: str = "") -> str:
    """The A310 deck, with ``old`` replaced by ``new``."""
    text = A310.read_text(encoding="utf-8")
    assert old in text
    return text.replace(old, new) if old else text


# ----------------------------------------------------------------------------- files
BAD_FILES = [
    pytest.param(
        "name: x\nmass: " + "[" * 5000 + "]" * 5000 + "\n",
        "bad.yaml:2: ",
        id="deep-flow-nesting",
    ),
    pytest.param(
        "name: x\n" + "".join("  " * i + f"k{i}:\n" for i in range(80)) + "  " * 80 + "v: 1\n",
        "bad.yaml:52: expected at most 50 levels of nesting, found more",
        id="deep-block-nesting",
    ),
    pytest.param(
        'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]\n'
        + "".join(
            f"{n}: &{n} [" + ",".join([f"*{p}"] * 9) + "]\n"
            for p, n in zip("abcdefgh", "bcdefghi", strict=True)
        )
        + "? *i\n: 1\n",
        "expected aliases that stand for at most 100,000 values, found more (*e)",
        id="billion-laughs",
    ),
    pytest.param("a: &a [1, *a]\n", "bad.yaml:1: expected an alias of a finished value", id="rec"),
    pytest.param(
        'name: "a\x01b"\n',
        "bad.yaml:1: expected printable text, found the control character '\\x01' (U+0001)",
        id="control-character",
    ),
    pytest.param(
        "mass: {m: " + "9" * 400 + "}\n",
        "bad.yaml:1: expected a number within ±1.8e308, found an integer of 400 digits",
        id="400-digit-integer",
    ),
    pytest.param(
        "mass: {m: " + "9" * 5000 + "}\n",
        "bad.yaml:1: expected a number within ±1.8e308, found an integer of 5000 digits",
        id="5000-digit-integer",
    ),
    pytest.param(
        "name: 2001-02-30\n",
        "bad.yaml:1: expected a valid timestamp, found '2001-02-30' (day is out of range for month)",
        id="bad-date",
    ),
    pytest.param(
        "name: !!python/object/apply:os.system ['true']\n",
        "bad.yaml:1: expected plain YAML data, found the tag",
        id="python-tag",
    ),
]


@pytest.mark.parametrize(("text", "message"), BAD_FILES)
def test_bad_yaml_is_one_line_in_bounded_time(tmp_path, capsys, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    started = time.perf_counter()
    code, _, err = run(capsys, "trim", path, *COND)
    assert time.perf_counter() - started < 5
    assert code == 2
    line = one_error_line(err)
    assert line.startswith(f"symflight: error: {tmp_path}/")
    assert message in line


def test_big_file_and_dev_zero_are_refused_unread(tmp_path, capsys):
    big = tmp_path / "big.yaml"
    big.write_bytes(b"name: x\n" + b"# padding\n" * 200_000)
    code, _, err = run(capsys, "trim", big, *COND)
    assert code == 2
    assert one_error_line(err).endswith(
        "big.yaml: expected a file of at most 1024 kB, found a larger one"
    )
    study = tmp_path / "s.yaml"
    study.write_text("aircraft: /dev/zero\ngrid: {V: [200], H: [0]}\n")
    code, _, err = run(capsys, "study", study, "--out", tmp_path / "out")
    assert code == 2
    assert "/dev/zero: expected a file of at most 1024 kB" in one_error_line(err)


def test_invalid_utf8_names_the_line(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_bytes(b"name: x\ndescription: \xff\xfe\n")
    code, _, err = run(capsys, "trim", path, *COND)
    assert code == 2
    assert one_error_line(err).endswith("bad.yaml:2: expected UTF-8 text, found the byte b'\\xff'")


def test_keys_and_values_are_echoed_escaped_and_truncated(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(deck_text("  m: 120000 kg", '  m: "' + "x" * 5000 + '"') + '"bad\\nkey": 1\n')
    code, _, err = run(capsys, "trim", path, *COND)
    assert code == 2
    line = one_error_line(err)
    assert "(5000 characters)" in line and len(line) < 250
    path.write_text(deck_text() + '"bad\\nkey\\u2028": 1\n')
    code, _, err = run(capsys, "trim", path, *COND)
    assert "'bad\\nkey\\u2028': unknown key" in one_error_line(err)


def test_error_family_renders_one_line():
    error = DeckError("f.yaml", "a\nb", "expected x, found " + "y\n" * 1000, 3)
    text = str(error)
    assert "\n" not in text and len(text) < 800 and text.startswith("f.yaml:3 a\\nb: ")
    assert "\n" not in str(UsageError("-c V=\n1", "bad\rvalue"))
    assert shown("x" * 100, 10) == "'xxxxxxx…' (100 characters)"
    assert shown(10**5000) == "an integer of many digits"
    assert shown({"a": 1}) == "a mapping" and shown(None) == "nothing"
    assert one_line("a\x1eb") == "a\\x1eb"


def test_quantities_refuse_huge_numbers_and_long_texts_fast():
    with pytest.raises(QuantityError, match="beyond ±1.8e308"):
        parse_quantity(10**400, "mass")
    started = time.perf_counter()
    with pytest.raises(QuantityError, match=r"\(100004 characters\)"):
        parse_quantity("1 x" + " " * 100_000 + "y", "length")
    assert time.perf_counter() - started < 0.1


def test_control_characters_on_the_command_line_stay_on_one_line(capsys):
    with pytest.raises(SystemExit) as info:
        main(["check", "\x1e", "5\x17\nx"])
    assert info.value.code == 2
    assert "\\x17\\nx" in one_error_line(capsys.readouterr().err)
    code, _, err = run(capsys, "trim", A310, "-c", "V=2\n50", "-c", "H=0")
    assert code == 2 and "V=2\\n50" in one_error_line(err)


def test_an_unexpected_exception_is_one_line_and_debug_shows_it(capsys, monkeypatch):
    from symflight.cli import trim_cmd

    def boom(args):
        raise ValueError("something\nunexpected")

    parser = build_parser()
    monkeypatch.setattr(trim_cmd, "run", boom)
    monkeypatch.setattr("symflight.cli.build_parser", lambda: _with_func(parser, boom))
    code, _, err = run(capsys, "trim", A310, *COND)
    assert code == 2
    assert one_error_line(err) == (
        "symflight: internal error: ValueError: something\\nunexpected "
        "(a bug; --debug shows the traceback)"
    )
    with pytest.raises(ValueError):
        main(["trim", str(A310), *COND, "--debug"])


def _with_func(parser, func):
    for action in parser._subparsers._group_actions:
        for sub in action.choices.values():
            sub.set_defaults(func=func)
    return parser


# ----------------------------------------------------------------------------- chatter
NAN_SOLVE = """
import casadi
x = casadi.SX.sym("x")
solver = casadi.nlpsol("s", "ipopt", {"x": x, "f": casadi.sqrt(x) + x**2},
                       {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                        "ipopt.max_iter": 5})
solver(x0=-1)  # sqrt of a negative number: CasADi's "NaN detected" warnings
"""


def _nan_trim(args):
    """A command whose solve prints CasADi's NaN warnings, then finds no trim."""
    from symflight.errors import TrimError

    exec(NAN_SOLVE, {})
    raise TrimError({"V": 250.0, "H": 4000.0}, "no equilibrium found")


def test_casadi_nan_warnings_are_not_shown(capsys, monkeypatch):
    parser = build_parser()
    monkeypatch.setattr("symflight.cli.build_parser", lambda: _with_func(parser, _nan_trim))
    code, out, err = run(capsys, "trim", A310, *COND)
    assert code == 1 and out == ""
    assert one_error_line(err) == (
        "symflight: no trim at V=250 m/s, H=4000 m: no equilibrium found"
    )
    code, _, err = run(capsys, "trim", A310, *COND, "--verbose")
    assert code == 1 and "NaN detected" in err  # --verbose shows them


def test_casadi_nan_warnings_are_not_shown_cold():
    """The same from a shell (the real file descriptors)."""
    script = textwrap.dedent(
        f"""
        import sys
        import symflight.cli as cli
        from symflight.cli import trim_cmd

        def run(args):
            from symflight.errors import TrimError
            exec({NAN_SOLVE!r}, {{}})
            raise TrimError({{"V": 250.0, "H": 4000.0}}, "no equilibrium found")

        trim_cmd.run = run
        parser = cli.build_parser
        def build():
            p = parser()
            p._subparsers._group_actions[0].choices["trim"].set_defaults(func=run)
            return p
        cli.build_parser = build
        sys.exit(cli.main(sys.argv[1:]))
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script, "trim", str(A310), *COND],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=False,
    )
    assert done.returncode == 1 and done.stdout == ""
    assert one_error_line(done.stderr).startswith("symflight: no trim at")


def test_quiet_stream_drops_casadi_lines_only():
    from symflight.cli.quiet import quiet

    target = io.StringIO()
    saved = sys.stderr
    sys.stderr = target
    try:
        with quiet():
            for piece in ["Ca", "sADi - 2026 WARNING(", '"NaN")\n', "C", "asa\n", "\rstudy 5%"]:
                sys.stderr.write(piece)
            warnings.warn("two\nlines", UserWarning, stacklevel=1)
            warnings.warn("overflow", RuntimeWarning, stacklevel=1)
            sys.stderr.write("Ca")
    finally:
        sys.stderr = saved
    assert target.getvalue() == "Casa\n\rstudy 5%symflight: warning: two\\nlines\nCa"


_PIECES = ["CasADi - 2026 WARNING(x)\n", "Ca\n", "C", "study: 1/2\n", "\r 5%", "CasADi -", "x\n"]


@given(st.lists(st.sampled_from([*_PIECES, "\n", " ", "CasADi - "]), max_size=12), st.data())
@settings(max_examples=200, deadline=None, derandomize=True, database=None)
def test_quiet_filter_drops_exactly_the_casadi_lines(lines, data):
    """However a text is cut into writes, what comes out is the text without the lines
    that start with CasADi's prefix."""
    from symflight.cli.quiet import _Filtered

    text = "".join(lines)
    cuts = sorted(data.draw(st.lists(st.integers(0, len(text)), max_size=8)))
    target = io.StringIO()
    stream = _Filtered(target)
    for start, stop in zip([0, *cuts], [*cuts, len(text)], strict=True):
        stream.write(text[start:stop])
    stream.release()
    kept = [line for line in re.split("(?<=\n)", text) if not line.startswith("CasADi - ")]
    assert target.getvalue() == "".join(kept)


# ----------------------------------------------------------------------------- studies
def write_study(tmp_path: Path, body: str, name: str = "s.yaml") -> Path:
    path = tmp_path / name
    path.write_text(f"aircraft: {A310}\n" + textwrap.dedent(body).lstrip(), encoding="utf-8")
    return path


BAD_STUDIES = [
    pytest.param(
        """
        grid: {V: [200], H: [0]}
        samples: {num: 3, seed: -1, vary: {mass.m: {dist: normal, rel: 0.1}}}
        """,
        "s.yaml:3 samples.seed: expected a whole number >= 0, found -1",
        id="negative-seed",
    ),
    pytest.param(
        """
        grid: {V: [200], H: [0]}
        samples: {num: 10000000000, vary: {mass.m: {dist: normal, rel: 0.1}}}
        """,
        "s.yaml:3 samples.num: expected at most 100,000,000 points, found 10,000,000,000 "
        "(grid 1 × cases 1 × samples 10,000,000,000)",
        id="samples-1e10",
    ),
    pytest.param(
        """
        grid: {V: [200], H: [0]}
        samples: {num: 60000000, vary: {mass.m: {dist: normal, rel: 0.1}}}
        """,
        "s.yaml:3 samples.num: expected at most 50,000,000 values drawn",
        id="samples-memory",
    ),
    pytest.param(
        "grid: {V: {from: 100, to: 200, num: 1.0e+9}, H: [0]}\n",
        "s.yaml:2 grid.V.num: expected at most 100,000,000 points, found 1,000,000,000",
        id="grid-num-1e9",
    ),
    pytest.param(
        "grid: {V: {from: 100 kt, to: 200 kt, step: 1e-6 kt}, H: [0]}\n",
        "s.yaml:2 grid.V.step: expected at most 100,000,000 points",
        id="grid-step",
    ),
    pytest.param(
        "grid: {V: [200], H: [0]}\nchunk: 100000000\n",
        "s.yaml:3 chunk: expected at most 1,000,000 points a chunk, found 100,000,000",
        id="chunk",
    ),
    pytest.param(
        "grid: {V: [200], H: [0]}\nplots:\n" + "  - {y: short_period.wn, x: V}\n" * 201,
        "s.yaml:3 plots: expected at most 200 plots, found 201",
        id="plots",
    ),
    pytest.param(
        """
        grid: {V: [200, 250], H: [0, 1000]}
        plots:
          - {y: short_period.wn, x: V, where: {H: 1 parsec}}
        """,
        "s.yaml:4 plots[0].where.H: expected a length (a number in m or e.g. '13000 ft'), "
        "found unknown unit 'parsec'",
        id="where-unit",
    ),
    pytest.param(
        """
        grid: {V: [200, 250], H: [0, 1000]}
        plots:
          - {y: short_period.wn, x: V, where: {H: 500}}
        """,
        "s.yaml:4 plots[0].where.H: expected one of the study's values of H (0, 1000 m), found 500",
        id="where-not-in-grid",
    ),
    pytest.param(
        """
        grid: {V: [200, 250], H: [0]}
        samples: {num: 3, vary: {mass.m: {dist: normal, rel: 0.1}}}
        plots:
          - {y: short_period.wn, x: V, where: {mass.m: 120 t}}
        """,
        "s.yaml:5 plots[0].where.mass.m: expected a grid, case or condition input",
        id="where-sampled",
    ),
]


@pytest.mark.parametrize(("body", "message"), BAD_STUDIES)
def test_bad_study_fails_before_any_work(tmp_path, capsys, body, message):
    path = write_study(tmp_path, body)
    started = time.perf_counter()
    code, _, err = run(capsys, "study", path, "--out", tmp_path / "out")
    assert time.perf_counter() - started < 5
    assert code == 2
    assert one_error_line(err).startswith(f"symflight: error: {tmp_path}/{message}")
    assert not (tmp_path / "out").exists()  # refused before computing or writing


def test_check_study_tree_directly():
    from symflight.errors import StudyError
    from symflight.study.limits import check_study_tree

    check_study_tree({"grid": {"V": {"from": 1, "to": 2, "num": 100}}, "samples": {"num": 7}}, "s")
    with pytest.raises(StudyError, match="cases 10,000 × samples 100,000"):
        check_study_tree({"cases": [{}] * 10_000, "samples": {"num": 100_000}}, "s")


SMALL = textwrap.dedent(
    """
    grid: {V: [200, 250], H: [0, 1000]}
    chunk: 2
    table: csv
    """
)


def test_unwritable_out_is_one_line(tmp_path, capsys, monkeypatch):
    path = write_study(tmp_path, SMALL)
    (tmp_path / "file").write_text("x")
    code, _, err = run(capsys, "study", path, "--out", tmp_path / "file" / "sub")
    assert code == 2
    assert one_error_line(err) == (
        f"symflight: error: --out: cannot write {tmp_path}/file/sub: Not a directory"
    )
    from symflight.study.storage import Store

    def denied(self, k, cols):
        raise PermissionError(13, "Permission denied", str(self.chunk_path(k)))

    monkeypatch.setattr(Store, "write_chunk", denied)
    code, _, err = run(capsys, "study", path, "--out", tmp_path / "ro")
    assert code == 2
    assert one_error_line(err).endswith("chunk-000000.arrow: Permission denied")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_read_only_out_is_one_line(tmp_path, capsys):
    path = write_study(tmp_path, SMALL)
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o555)
    code, _, err = run(capsys, "study", path, "--out", ro)
    assert code == 2 and "Permission denied" in one_error_line(err)


def test_out_folder_is_locked_while_written(tmp_path, capsys):
    from symflight.study.storage import lock_folder

    path = write_study(tmp_path, SMALL)
    out = tmp_path / "out"
    with lock_folder(out):
        code, _, err = run(capsys, "study", path, "--out", out)
    assert code == 2
    assert one_error_line(err) == (
        f"symflight: error: --out: {out} is being written by another symflight study "
        f"(process {os.getpid()}); wait for it to end or choose another --out"
    )
    assert not (out / "study.json").exists()
    assert run(capsys, "study", path, "--out", out)[0] == 0  # released: the lock is gone
    assert not (out / ".symflight.lock").exists()


def test_old_plots_are_removed_when_a_study_starts_afresh(tmp_path, capsys):
    out = tmp_path / "out"
    first = write_study(tmp_path, SMALL + "plots: [{y: short_period.wn, x: V, series: H}]\n")
    assert run(capsys, "study", first, "--out", out)[0] == 0
    old = out / "short_period.wn-vs-V-by-H.png"
    assert old.exists()
    (out / "mine.png").write_bytes(b"not a plot of the study")
    second = write_study(tmp_path, SMALL + "plots: [{y: phugoid.wn, x: V, series: H}]\n", "t.yaml")
    assert run(capsys, "study", second, "--out", out)[0] == 0
    assert not old.exists()
    assert (out / "phugoid.wn-vs-V-by-H.png").exists() and (out / "mine.png").exists()


def test_workers_used_and_rates_are_told(tmp_path, capsys):
    path = write_study(tmp_path, SMALL.replace("chunk: 2", "chunk: 10"))
    code, out, err = run(capsys, "study", path, "--out", tmp_path / "o", "--workers", "2")
    assert code == 0
    assert "--workers 2: 1 used, as this run computes 1 chunk of at most 10 points" in out
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["workers"] == "1 process" and summary["workers_note"].startswith("--workers 2")
    progress_rate = (
        err.strip().splitlines()[-1].split(", ")[1]
    )  # "study: 4/4 points (100 %), 43 points/s, ETA 0.0 s"
    rate = round(summary["computed"] / summary["compute_time"])
    assert progress_rate == f"{rate} points/s"
    assert f"({rate} points/s; 1 process" in out


def test_many_series_get_a_colour_bar():
    import matplotlib.pyplot as plt

    from symflight.study import plots

    colors, scale = plots._palette(plt, list(range(200)))
    assert scale is not None and len(colors) == 200
    assert plots._palette(plt, list(range(5)))[1] is None
    assert plots._palette(plt, [f"case{i}" for i in range(20)])[1] is None


def test_scheduler_address_is_checked_and_fails_fast(tmp_path, capsys, monkeypatch):
    pytest.importorskip("distributed")
    path = write_study(tmp_path, SMALL)
    code, _, err = run(capsys, "study", path, "--scheduler", "notaurl")
    assert code == 2
    assert one_error_line(err) == (
        "symflight: error: --scheduler notaurl: expected an address such as tcp://host:8786, "
        "found 'notaurl'"
    )
    from symflight.study import dask_backend

    monkeypatch.setattr(dask_backend, "CONNECT_TIMEOUT", 1.0)
    started = time.perf_counter()
    code, _, err = run(
        capsys, "study", path, "--out", tmp_path / "o", "--scheduler", "tcp://127.0.0.1:1"
    )
    assert time.perf_counter() - started < 8
    assert code == 2
    assert one_error_line(err).startswith(
        "symflight: error: --scheduler: cannot reach the Dask scheduler at 'tcp://127.0.0.1:1'"
    )
    assert not (tmp_path / "o").exists()  # nothing touched


def _children(pid: int) -> list[int]:
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as stream:
                    fields = stream.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry))
    return found


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as stream:
            return stream.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_workers_die_with_their_parent(tmp_path):
    path = write_study(
        tmp_path,
        """
        grid: {V: {from: 100, to: 300, num: 400}, H: {from: 0, to: 11000, num: 500}}
        outputs: [trim, linear, modes, approximations, flying_qualities]
        chunk: 2000
        """,
    )
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "symflight", "study", str(path), "--out", str(out)]
    env = {**os.environ, "SYMFLIGHT_CACHE_DIR": str(tmp_path / "cache")}  # not the suite's
    proc = subprocess.Popen(
        [*argv, "--workers", "2"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        cwd=ROOT,
        env=env,
    )
    kids: list[int] = []
    deadline = time.monotonic() + 60
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            kids = _children(proc.pid)
            if len(kids) >= 2 and (out / "chunks").is_dir() and any((out / "chunks").iterdir()):
                break
            time.sleep(0.02)
        assert len(kids) >= 2 and proc.poll() is None, "the study ended before its workers ran"
        second = subprocess.run(
            argv, capture_output=True, text=True, cwd=ROOT, env=env, check=False
        )
        assert second.returncode == 2
        assert "is being written by another symflight study" in one_error_line(second.stderr)
    finally:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and any(_alive(k) for k in kids):
        time.sleep(0.05)
    alive = [k for k in kids if _alive(k)]
    for k in alive:
        os.kill(k, signal.SIGKILL)
    assert not alive, "workers outlived their parent"


# ----------------------------------------------------------------------------- rough edges
def test_mat_errors_and_the_path_written(tmp_path, capsys):
    code, _, err = run(capsys, "linearize", A310, *COND, "--mat", "/nonexistent/x.mat")
    assert code == 2
    assert one_error_line(err) == (
        "symflight: error: --mat /nonexistent/x.mat: cannot write the file: "
        "the folder '/nonexistent' does not exist"
    )
    folder = tmp_path / "dir"
    folder.mkdir()
    code, out, _ = run(capsys, "linearize", A310, *COND, "--mat", folder)
    assert code == 0 and out.rstrip().endswith(f"wrote {folder}.mat")
    assert (tmp_path / "dir.mat").exists()
    code, _, err = run(capsys, "linearize", A310, *COND, "--mat", f"{folder}/")
    assert code == 2 and "found a folder" in one_error_line(err)


def test_trim_and_linearize_help_describe_the_command():
    parser = build_parser()
    subs = next(a for a in parser._actions if a.dest == "command").choices
    for name in ("trim", "linearize"):
        assert subs[name].description and len(subs[name].description) > 80


def test_report_prints_a_header(tmp_path, capsys):
    code, out, _ = run(
        capsys, "report", A310, *COND, "--out", tmp_path / "r", "--format", "json",
        "--set", "aero.Cm.alphadot=0",
    )  # fmt: skip
    assert code == 0
    assert out.splitlines()[0] == (
        f"Airbus A310 ({A310}), longitudinal model, at V=250 m/s, H=4000 m; aero.Cm.alphadot=0"
    )


def test_json_records_the_resolved_deck(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    code, out, _ = run(capsys, "linearize", "aircraft/a310.yaml", *COND, "--json")
    record = json.loads(out)
    assert code == 0 and record["deck"] == "aircraft/a310.yaml"
    assert record["deck_resolved"] == str(A310) and Path(record["deck_resolved"]).exists()


def test_gitignore_ignores_virtual_environments():
    lines = (ROOT / ".gitignore").read_text().splitlines()
    assert ".venv/" in lines and ".hypothesis/" in lines


# ----------------------------------------------------------------------------- issue 17
_CM = "  Cm: {zero: -0.025, alpha: -1.246, q: -7.5, alphadot: -2.5, elevator: -1.46}\n"


def _cm_table(breakpoints: str, extra: str = "") -> str:
    return deck_text(
        _CM,
        "  Cm:\n    zero: -0.025\n    alpha: -1.246\n    q: -7.5\n    alphadot: -2.5\n"
        f"    elevator: -1.46\n    tables:\n      t:\n        breakpoints: {breakpoints}\n"
        f"        data: [0, 0]\n{extra}",
    )


TABLE_TERMS = [
    pytest.param(
        _cm_table("{alpha: [-1, 1]}", "        times: {aileron: 1}\n"), 0, "", id="aileron"
    ),
    pytest.param(_cm_table("{alpha: [-1, 1]}", "        times: {rudder: 2}\n"), 0, "", id="rudder"),
    pytest.param(_cm_table("{p_hat: [-1, 1]}"), 0, "", id="p_hat"),
    pytest.param(_cm_table("{r_hat: [-1, 1]}"), 0, "", id="r_hat"),
    pytest.param(
        _cm_table("{alpha: [-1, 1]}", "        times: {throttle: 1}\n"),
        2,
        "aero.Cm.tables.t.times.throttle: expected a variable of an aerodynamic table: alpha, "
        "beta, elevator, aileron, rudder, q_hat, p_hat, r_hat, alphadot_hat, Mach, H; found "
        "'throttle'",
        id="throttle",
    ),
    pytest.param(
        _cm_table("{alpha: [-1, 1]}", "        times: {q_hat: -1}\n"),
        2,
        "aero.Cm.tables.t.times.q_hat: expected a positive integer power (1 to 10), found -1",
        id="negative-power",
    ),
]


@pytest.mark.parametrize(("text", "code", "message"), TABLE_TERMS)
@pytest.mark.parametrize("model", ["longitudinal", "six_dof"])
def test_table_terms_of_any_variable_trim_or_are_refused(
    tmp_path, capsys, text, code, message, model
):
    """Issue 17: each of these ended in ``internal error: KeyError`` or ``ZeroDivisionError``
    (the longitudinal estimate is the 6-DOF trim's guess): a lateral variable is 0 in
    symmetric flight, the throttle and a negative power are refused at load."""
    path = tmp_path / "t.yaml"
    path.write_text(text)
    got, out, err = run(capsys, "trim", path, "--model", model, *COND)
    assert got == code, err
    if code:
        line = one_error_line(err)
        assert line == f"symflight: error: {path}:33 {message}"
    else:
        assert "alpha              2.2672 deg" in out and err == ""
