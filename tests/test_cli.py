"""The command line: outputs, JSON schema, --mat round trip, check, and bad input."""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import symflight as sf
from symflight.cli import main
from symflight.io.matfile import read_mat

ROOT = Path(__file__).resolve().parent.parent
A310 = ["aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_trim_human(capsys):
    code, out, err = run(capsys, "trim", *A310)
    assert code == 0 and err == ""
    assert "Airbus A310" in out
    assert "  alpha              2.2672 deg\n" in out
    assert "  throttle           80.347 %\n" in out
    assert "converged" in out


def test_trim_json_schema(capsys):
    code, out, _ = run(capsys, "trim", *A310, "--set", "aero.Cm.alphadot=0", "--json")
    record = json.loads(out)
    assert code == 0
    assert record["aircraft"] == "Airbus A310"
    assert record["deck"] == "aircraft/a310.yaml"
    assert record["set"] == {"aero.Cm.alphadot": 0}  # a number, as given
    assert record["condition"] == {"V": 250.0, "H": 4000.0, "gamma": 0.0}
    trim = record["trim"]
    assert set(trim["states"]) == {"V", "gamma", "q", "alpha", "H", "x"}
    assert set(trim["controls"]) == {"throttle", "elevator"}
    assert trim["converged"] is True and trim["residual"] <= 1e-9
    assert trim["states"]["alpha"] == pytest.approx(math.radians(2.2671712), rel=1e-6)


def test_linearize_json_schema(capsys):
    code, out, _ = run(capsys, "linearize", *A310, "--states", "V,gamma,q,H,alpha", "--json")
    record = json.loads(out)
    assert code == 0
    for key in (
        "aircraft",
        "deck",
        "set",
        "condition",
        "trim",
        "states",
        "inputs",
        "A",
        "B",
        "eigenvalues",
        "modes",
    ):
        assert key in record
    assert record["states"] == ["V", "gamma", "q", "H", "alpha"]
    assert record["inputs"] == ["throttle", "elevator"]
    assert np.shape(record["A"]) == (5, 5) and np.shape(record["B"]) == (5, 2)
    assert len(record["eigenvalues"]) == 5 and all(len(e) == 2 for e in record["eigenvalues"])
    names = [m["name"] for m in record["modes"]]
    assert names == ["short_period", "phugoid", "height"]
    for m in record["modes"]:
        assert {
            "name",
            "eigenvalues",
            "wn",
            "zeta",
            "period",
            "settling_time",
            "time_to_half",
        } <= set(m)
    # the JSON numbers are the API's numbers
    op = sf.trim(sf.build_model(sf.load_deck("aircraft/a310.yaml")), V=250, H=4000)
    lin = sf.linearize(op, "V,gamma,q,H,alpha")
    np.testing.assert_array_equal(np.array(record["A"]), lin.A)
    np.testing.assert_array_equal(np.array(record["B"]), lin.B)


def test_linearize_human(capsys):
    code, out, _ = run(capsys, "linearize", "aircraft/vant.yaml", "-c", "V=33", "-c", "H=30")
    assert code == 0
    assert "short_period" in out and "phugoid" in out and "height" in out
    assert out.count("\nA ") == 1 and "elevator" in out


def test_units_on_command_line(capsys):
    code, out, _ = run(
        capsys,
        "trim",
        "aircraft/a310.yaml",
        "-c",
        "V=486kt",
        "-c",
        "H=13000ft",
        "-c",
        "gamma=1deg",
        "--json",
    )
    cond = json.loads(out)["condition"]
    assert cond["V"] == pytest.approx(486 * 1852 / 3600, rel=1e-14)
    assert cond["H"] == pytest.approx(13000 * 0.3048, rel=1e-14)
    assert cond["gamma"] == pytest.approx(math.radians(1), rel=1e-14)


def test_mat_round_trip(capsys, tmp_path):
    path = tmp_path / "out.mat"
    code, _, _ = run(
        capsys,
        "linearize",
        *A310,
        "--states",
        "V,gamma,q,alpha",
        "--inputs",
        "elevator",
        "--mat",
        str(path),
        "--json",
    )
    assert code == 0
    data = read_mat(path)
    op = sf.trim(sf.build_model(sf.load_deck("aircraft/a310.yaml")), V=250, H=4000)
    lin = sf.linearize(op, "V,gamma,q,alpha", "elevator")
    np.testing.assert_array_equal(data["A"], lin.A)
    np.testing.assert_array_equal(data["B"], lin.B)
    assert data["state_names"] == ["V", "gamma", "q", "alpha"]
    assert data["input_names"] == ["elevator"]
    assert data["state_units"] == ["m/s", "rad", "rad/s", "rad"]
    np.testing.assert_array_equal(data["x0"], lin.x0)


def test_check_golden(capsys, tmp_path):
    golden = tmp_path / "golden.json"
    code, out, _ = run(capsys, "linearize", *A310, "--json")
    golden.write_text(out)
    code, out, _ = run(capsys, "check", str(golden))
    assert code == 0 and out.startswith("OK: ")
    # a drifted golden file: one A entry moved by 1e-6 relative
    record = json.loads(golden.read_text())
    record["A"][2][3] *= 1 + 1e-6
    golden.write_text(json.dumps(record))
    code, out, _ = run(capsys, "check", str(golden))
    assert code == 1
    assert "A[q,alpha]" in out and "FAIL: 1 of" in out
    code, out, _ = run(capsys, "check", str(golden), "--rtol", "1e-5")
    assert code == 0


def test_check_fd(capsys):
    code, out, _ = run(
        capsys, "check", "aircraft/mirage.yaml", "-c", "V=200", "-c", "H=3000", "--fd"
    )
    assert code == 0 and out.startswith("OK: 35 entries")


BAD = [
    (
        ["trim", "aircraft/a310.yaml", "-c", "V=250"],
        2,
        "symflight: error: -c: missing flight condition 'H' (e.g. -c H=...)",
    ),
    (
        ["trim", "aircraft/a310.yaml", "-c", "V=250", "-c", "Hh=4000"],
        2,
        "symflight: error: -c Hh=4000: unknown condition 'Hh'; did you mean 'H'?",
    ),
    (
        ["trim", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000 furlong"],
        2,
        "symflight: error: -c H=4000 furlong: expected a length (a number in m or e.g. '13000 ft'), "
        "found unknown unit 'furlong' (known units: m, km, cm, mm, ft, in, nmi)",
    ),
    (
        ["trim", "aircraft/a310.yaml", "-c", "V=fast", "-c", "H=0"],
        2,
        "symflight: error: -c V=fast: expected a speed (a number in m/s or e.g. '486 kt'), found 'fast'",
    ),
    (
        ["trim", "aircraft/a310.yaml", "-c", "V250", "-c", "H=0"],
        2,
        "symflight: error: -c V250: expected NAME=VALUE",
    ),
    (
        ["trim", *A310, "--set", "aero.Cm.alfa=1"],
        2,
        "symflight: error: --set aero.Cm.alfa: unknown key; did you mean 'alpha'?",
    ),
    (
        ["trim", *A310, "--set", "aero.Cm.alpha=abc"],
        2,
        "symflight: error: --set aero.Cm.alpha: expected a number, found 'abc'",
    ),
    (["trim", *A310, "--set", "mass.m"], 2, "symflight: error: --set mass.m: expected NAME=VALUE"),
    (
        ["linearize", *A310, "--states", "V,gama,q"],
        2,
        "symflight: error: --states: unknown state 'gama'; did you mean 'gamma'?",
    ),
    (
        ["linearize", *A310, "--states", "V,V"],
        2,
        "symflight: error: --states: expected each name once, found 'V' twice",
    ),
    (
        ["linearize", *A310, "--inputs", "rudder"],
        2,
        "symflight: error: --inputs: unknown input 'rudder'; expected one of: throttle, elevator",
    ),
    (
        ["trim", "aircraft/nope.yaml", "-c", "V=250", "-c", "H=0"],
        2,
        "symflight: error: aircraft/nope.yaml: file not found",
    ),
    (
        ["trim", "aircraft/a310.yaml", "-c", "V=60", "-c", "H=0"],
        1,
        "symflight: no trim at V=60 m/s, H=0 m: needs alpha 24.1° (limit 20°)",
    ),
    (["check", "aircraft/nope.json"], 2, "symflight: error: aircraft/nope.json: file not found"),
    (
        ["check", "aircraft/a310.yaml"],
        2,
        "symflight: error: aircraft/a310.yaml:1: expected JSON, found a syntax error: Expecting value",
    ),
    (["frobnicate"], 2, "symflight: error: argument COMMAND: invalid choice: 'frobnicate'"),
]


@pytest.mark.parametrize(("argv", "code", "message"), BAD, ids=[" ".join(b[0]) for b in BAD])
def test_bad_command_line(capsys, argv, code, message):
    with pytest.raises(SystemExit) if argv == ["frobnicate"] else _nothing() as info:
        got, out, err = run(capsys, *argv)
    if argv == ["frobnicate"]:
        got = info.value.code
        err = capsys.readouterr().err
    assert got == code
    assert err.startswith(message)
    assert err.count("\n") == 1 and "Traceback" not in err


class _nothing:
    def __enter__(self):
        return None

    def __exit__(self, *exc):
        return False


def test_bad_deck_through_cli_and_debug(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open("aircraft/a310.yaml").read().replace("alpha: -1.246", "alpha: abc"))
    code, _, err = run(capsys, "trim", str(bad), "-c", "V=250", "-c", "H=0")
    assert code == 2
    assert err == f"symflight: error: {bad}:23 aero.Cm.alpha: expected a number, found 'abc'\n"
    with pytest.raises(sf.DeckError):
        main(["trim", str(bad), "-c", "V=250", "-c", "H=0", "--debug"])


def test_entry_points_cold():
    """`python -m symflight` and the `symflight` script, as a user runs them."""
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    done = subprocess.run(
        [sys.executable, "-m", "symflight", "linearize", *A310, "--json"],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["modes"][0]["name"] == "short_period"
    bad = subprocess.run(
        [sys.executable, "-m", "symflight", "trim", "aircraft/a310.yaml", "-c", "V=250"],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "Traceback" not in bad.stderr


def test_commands_ending_without_teardown_leave_whole_output_and_files(tmp_path):
    """``loops`` ends by ``os._exit`` (cli.QUICK_COMMANDS): its JSON on a pipe is
    whole and its charts are complete PNG files (each ends with its IEND chunk)."""
    from symflight.cli import QUICK_COMMANDS

    assert {"trim", "linearize", "check", "loops", "freq"} <= QUICK_COMMANDS
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    deck = ["aircraft/a310_yd.yaml", "-c", "V=250", "-c", "H=4000"]
    done = subprocess.run(
        [sys.executable, "-m", "symflight", "loops", *deck, "--json", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    record = json.loads(done.stdout)
    charts = [p for loop in record["loops"] for p in loop["plots"].values()]
    assert charts
    for chart in charts:
        data = open(chart, "rb").read()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[-8:-4] == b"IEND", chart


def test_verbose_solver_output_goes_to_stderr():
    """--verbose shows IPOPT's own output, on stderr: --json stays one parseable object."""
    done = subprocess.run(
        [sys.executable, "-m", "symflight", "trim", *A310, "--json", "--verbose"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0
    assert json.loads(done.stdout)["trim"]["converged"] is True
    assert "This is Ipopt version" in done.stderr


def test_help_imports_no_heavy_module():
    """Building the parser (``symflight --help``) loads neither numpy, CasADi nor pydantic."""
    import subprocess
    import sys

    code = (
        "import sys; from symflight.cli import build_parser; build_parser(); "
        "print(sorted(m for m in ('numpy', 'casadi', 'pydantic', 'yaml', 'scipy', "
        "'matplotlib', 'pyarrow') if m in sys.modules))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_set_values_are_numbers_in_json_where_they_were_numbers(capsys):
    argv = [
        "trim",
        "aircraft/a310.yaml",
        "-c",
        "V=250",
        "-c",
        "H=4000",
        "--json",
        "--set",
        "mass.m=130t",
        "--set",
        "aero.Cm.alphadot=0",
        "--set",
        "aero.CD.k2=0.061",
    ]
    assert main(argv) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["set"] == {"mass.m": "130t", "aero.Cm.alphadot": 0, "aero.CD.k2": 0.061}


def _help_texts() -> dict[str, str]:
    """Every subcommand's ``--help`` text (and the top level's), wrapping undone."""
    from symflight.cli import build_parser

    parser = build_parser()
    parsers = {"symflight": parser}
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            parsers.update(action.choices)
    texts = {}
    for name, sub in parsers.items():
        text = " ".join(sub.format_help().split())
        for action in sub._actions:  # a metavar (GOLDEN.json|DECK) is no example to copy
            if isinstance(action.metavar, str):
                text = text.replace(action.metavar, "METAVAR")
        texts[name] = text
    return texts


# NAME>=VALUE, NAME<=VALUE or a|b: copied into a shell unquoted, they redirect or pipe
SHELL_EXPRESSION = re.compile(r"[\w.]+(?:>=|<=|>|<|\|)[\w.=]+")
# a quoted span: opened after a space or bracket, closed before one (not the deck's)
QUOTED = re.compile(r"(?<!\w)'[^'\s][^']*'(?!\w)")


def test_help_examples_with_shell_operators_are_quoted(tmp_path):
    texts = _help_texts()
    assert {"trim", "linearize", "check", "design", "simulate", "report", "study"} <= set(texts)
    quoted_examples = []
    for name, text in texts.items():
        unquoted = QUOTED.sub("''", text)
        assert SHELL_EXPRESSION.findall(unquoted) == [], name
        quoted_examples += [q for q in QUOTED.findall(text) if SHELL_EXPRESSION.search(q)]
    assert "'dutch_roll.zeta>=0.19'" in quoted_examples and "'CAP<=3.6'" in quoted_examples
    # and copied into a shell, each is one argument, as written, and creates no file
    for example in quoted_examples:
        done = subprocess.run(
            ["bash", "-c", f"printf '%s\\n' --target {example}"],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            check=True,
        )
        assert done.stdout == f"--target\n{example[1:-1]}\n"
    assert list(tmp_path.iterdir()) == []


def test_ci_run_builds_a_fresh_venv_each_time(tmp_path):
    """.ci/run, with python3/python replaced by recorders: a new, empty venv every run."""
    script = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    log = tmp_path / "log"
    fake_python3 = bin_dir / "python3"
    fake_python3.write_text(
        "#!/usr/bin/env bash\n"
        f'echo "python3 $*" >> {log}\n'
        'venv="${@: -1}"\n'
        'test -z "$(ls -A "$venv")" || { echo "venv not empty" >> ' + str(log) + "; }\n"
        'mkdir -p "$venv/bin"\n'
        'printf \'PATH="%s:$PATH"\\n\' "$venv/bin" > "$venv/bin/activate"\n'
        'printf \'#!/usr/bin/env bash\\necho "python $* in %s" >> ' + str(log) + "\\n' "
        '"$venv" > "$venv/bin/python"\n'
        'chmod +x "$venv/bin/python"\n'
    )
    fake_python3.chmod(0o755)
    repo = tmp_path / "repo"
    (repo / ".ci").mkdir(parents=True)
    (repo / ".ci" / "run").write_text(script)
    env = {**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}", "TMPDIR": str(tmp_path)}
    for _ in range(2):
        subprocess.run(["bash", str(repo / ".ci" / "run")], env=env, check=True, cwd=tmp_path)
    lines = log.read_text().splitlines()
    venvs = [line.split()[-1] for line in lines if line.startswith("python3 -m venv --clear ")]
    assert len(venvs) == 2 and venvs[0] != venvs[1], lines
    assert "venv not empty" not in lines
    assert sum(line.startswith("python -m pytest -q in ") for line in lines) == 2
    assert all(not Path(v).exists() for v in venvs)  # removed at exit
