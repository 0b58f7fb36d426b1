"""The README's examples are run, so they cannot go stale."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from symflight.cli import main

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()


def _transcripts() -> list[tuple[str, list[str]]]:
    """``$ symflight ...`` lines of the README's text blocks and the lines shown after them."""
    found = []
    for block in re.findall(r"```text\n(.*?)```", README, flags=re.S):
        lines = block.splitlines()
        for i, line in enumerate(lines):
            if line.startswith("$ symflight "):
                shown = []
                for nxt in lines[i + 1 :]:
                    if nxt.startswith("$ "):
                        break
                    shown.append(nxt)
                found.append((line[2:], [s for s in shown if s.strip() and s.strip() != "..."]))
    return found


TRANSCRIPTS = _transcripts()


def test_readme_has_transcripts():
    assert len(TRANSCRIPTS) >= 3


@pytest.mark.parametrize(("command", "shown"), TRANSCRIPTS, ids=[t[0] for t in TRANSCRIPTS])
def test_readme_transcript(capsys, command, shown):
    main(command.split()[1:])
    captured = capsys.readouterr()
    printed = (captured.out + captured.err).splitlines()
    for line in shown:
        assert line in printed, line


def test_first_command_of_readme_is_the_main_job():
    first = re.search(r"```sh\n(.*?)\n```", README, flags=re.S).group(1)
    assert "pip install ." in first
    command = first.split("&& ")[-1]
    assert command.startswith("symflight linearize aircraft/a310.yaml")
    assert main(command.split()[1:]) == 0


def test_opening_commands_use_their_own_venvs():
    """The install command and the test command create different virtual environments, so
    the second never silently runs on what the first installed (issue 17)."""
    opening = re.findall(r"```sh\n(.*?)\n```", README, flags=re.S)[:2]
    venvs = [re.match(r"python3 -m venv (\S+) && \. (\S+)/bin/activate", c) for c in opening]
    assert all(venvs), opening
    assert [m.group(1) for m in venvs] == [m.group(2) for m in venvs]
    assert venvs[0].group(1) != venvs[1].group(1)


def test_report_sections_and_figures_as_the_readme_says(tmp_path):
    """The README's count of report sections and figures is the report's (issue 17: it said
    six and 8 when there were seven and 10)."""
    words = {"six": 6, "seven": 7, "eight": 8, "nine": 9}
    said = re.search(r"The report has (\w+) sections", README)
    figures = re.search(
        r"The A310's longitudinal report has (\d+)\s+figures, a 6-DOF report (\d+)", README
    )
    assert said and figures
    argv = ["report", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000", "--format", "md"]
    assert main([*argv, "--out", str(tmp_path / "l")]) == 0
    assert main([*argv, "--model", "six_dof", "--out", str(tmp_path / "s")]) == 0
    md = (tmp_path / "l" / "report.md").read_text(encoding="utf-8")
    assert len(re.findall(r"^## \d+\. ", md, flags=re.M)) == words[said.group(1)]
    assert len(list((tmp_path / "l").glob("*.png"))) == int(figures.group(1))
    assert len(list((tmp_path / "s").glob("*.png"))) == int(figures.group(2))


def test_benchmark_script_runs():
    done = subprocess.run(
        [sys.executable, "scripts/bench_core.py", "--repeat", "3", "--cold-repeat", "1"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert "in-process trim+linearize+modes" in done.stdout and "ratio" in done.stdout


def test_readme_study_example_is_a_valid_study(tmp_path):
    """The study YAML shown in the README loads (placed where the shipped studies live)."""
    from symflight.study import load_study

    blocks = [
        b
        for b in re.findall(r"```yaml\n(.*?)```", README, flags=re.S)
        if b.startswith("aircraft: ../")
    ]
    assert blocks
    path = ROOT / "aircraft" / "studies" / f".readme-{os.getpid()}.yaml"
    plans = []
    try:
        for block in blocks:
            path.write_text(block)
            plans.append(load_study(path))
    finally:
        path.unlink()
    assert plans[0].n_points == 101 * 6
    assert len(plans) >= 2 and plans[1].sensitivity_wrt == ("aero.Cm.q", "mass.m", "aero.Cm.alpha")


def test_readme_python_api_example_runs(capsys):
    """The README's Python API block runs as written (it once used an undefined ``t``)."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Python API") :]
    block = section[section.index("```python") + len("```python") : section.index("```\n", 10)]
    exec(compile(block, "README.md (Python API)", "exec"), {})
    out = capsys.readouterr().out
    assert "short_period" in out and "phugoid" in out
