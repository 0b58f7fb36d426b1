"""Regenerate the golden files of ``tests/test_golden.py`` -- ONLY ON PURPOSE.

The files in this folder freeze what symflight computes today (``trim --json``,
``linearize --json``, ``report``'s ``report.json``, ``study`` tables and summaries), so that a
refactor can be checked against them: ``python -m pytest -q tests/test_golden.py``.
Running this script overwrites them with whatever the importable ``symflight`` computes
*now*: a regression would silently become the new truth.  Run it only when a change of
the numbers is intended and understood, review the ``git diff`` of this folder, and
commit it together with the change that explains it.

What it does: every entry of :data:`ENTRIES` is run in process through
``symflight.cli.main(argv)``, with the current directory set to a scratch folder that
holds ``aircraft`` (a link to ``ROOT/aircraft``) and copies of the study files of this
folder at ``tests/golden/``, so the arguments are the same relative paths the test uses
from the repository root (``aircraft/a310.yaml``, ``tests/golden/study_small.yaml``).
The output (stdout, or a file of the ``--out`` folder; ``{out}`` in the arguments) is
stored byte for byte, and ``MANIFEST.json`` records every file with its arguments,
the expected exit status and where the numbers came from.

Usage::

    # code: whatever `import symflight` finds; decks: this checkout
    python tests/golden/regenerate.py

    # code and decks of a frozen checkout of a commit (how the shipped files were made)
    git worktree add /tmp/baseline HEAD
    cd /tmp/baseline && PYTHONPATH=/tmp/baseline/src \\
        python /work/main/tests/golden/regenerate.py --root /tmp/baseline

    # write somewhere else, e.g. to check that two runs agree byte for byte
    python tests/golden/regenerate.py --out /tmp/golden-a && diff -r tests/golden /tmp/golden-a

    # only some entries (names or glob patterns): the other files and their MANIFEST
    # entries are kept as they are; each regenerated entry records its own provenance
    python tests/golden/regenerate.py --only '*_jsbsim_*'

To add a golden file, add an entry to :data:`ENTRIES` (and a study file here if needed)
and regenerate it with ``--only NAME`` (the others untouched); the test picks up every
entry of ``MANIFEST.json``.
"""

from __future__ import annotations

import argparse
import contextlib
import fnmatch
import io
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent

A310 = "aircraft/a310.yaml"
MIRAGE = "aircraft/mirage.yaml"
VANT = "aircraft/vant.yaml"
F16 = "aircraft/f16.yaml"
#: the decks imported from JSBSim (scripts/import_jsbsim_decks.py) and their acceptance
#: conditions: airliners at FL300 M0.78, fighters at 10 000 ft 400 KCAS (geometric altitude)
JSBSIM_AIRLINER = {"Mach": "0.78", "H": "30000ft"}
JSBSIM_FIGHTER = {"CAS": "400kt", "H": "10000ft"}
JSBSIM_DECKS = {
    **{a: JSBSIM_AIRLINER for a in ("737", "A320", "B747", "MD11", "787-8", "global5000")},
    **{a: JSBSIM_FIGHTER for a in ("f16", "F4N")},
}
#: the 6-DOF body model on the A310 deck
SIX = ["--model", "six_dof"]


def _c(**condition: str) -> list[str]:
    out: list[str] = []
    for name, value in condition.items():
        out += ["-c", f"{name}={value}"]
    return out


def _tag(condition: dict[str, str]) -> str:
    """``Mach078_H30000ft`` of ``{"Mach": "0.78", "H": "30000ft"}`` (a file name's part)."""
    return "_".join(f"{k}{v.replace('.', '')}" for k, v in condition.items())


def _report(deck: str, *args: str) -> list[str]:
    return ["report", deck, *args, "--format", "json", "--out", "{out}"]


#: (golden file, argv, what is stored: "stdout" or the name of a file in the --out folder)
ENTRIES: list[tuple[str, list[str], str]] = [
    # linearize --json
    (
        "linearize_a310_V250_H4000.json",
        ["linearize", A310, *_c(V="250", H="4000"), "--json"],
        "stdout",
    ),
    (
        "linearize_a310_V250_H4000_Cmalphadot0.json",
        ["linearize", A310, *_c(V="250", H="4000"), "--set", "aero.Cm.alphadot=0", "--json"],
        "stdout",
    ),
    (
        "linearize_a310_V200_H0_gamma3deg.json",
        ["linearize", A310, *_c(V="200", H="0", gamma="3deg"), "--json"],
        "stdout",
    ),
    (
        "linearize_a310_V250_H4000_states_x.json",
        ["linearize", A310, *_c(V="250", H="4000"), "--states", "V,gamma,q,alpha,H,x", "--json"],
        "stdout",
    ),
    (
        "linearize_mirage_V250_H4000.json",
        ["linearize", MIRAGE, *_c(V="250", H="4000"), "--json"],
        "stdout",
    ),
    (
        "linearize_mirage_V200_H3000_Cmalphadot0.json",
        ["linearize", MIRAGE, *_c(V="200", H="3000"), "--set", "aero.Cm.alphadot=0", "--json"],
        "stdout",
    ),
    ("linearize_vant_V33_H30.json", ["linearize", VANT, *_c(V="33", H="30"), "--json"], "stdout"),
    (
        "linearize_vant_V28_H500_states_x.json",
        ["linearize", VANT, *_c(V="28", H="500"), "--states", "V,gamma,q,alpha,H,x", "--json"],
        "stdout",
    ),
    # the 6-DOF model (turn, sideslip, pull-up), a Mach condition and the F-16 (tables,
    # turbine): frozen before the architecture issue (18) moved the code into folders
    (
        "linearize_a310_6dof_V200_H3000_phi30deg.json",
        ["linearize", A310, *SIX, *_c(V="200", H="3000", phi="30deg"), "--json"],
        "stdout",
    ),
    (
        "linearize_a310_6dof_V200_H3000_beta5deg.json",
        ["linearize", A310, *SIX, *_c(V="200", H="3000", beta="5deg"), "--json"],
        "stdout",
    ),
    (
        "linearize_a310_6dof_V200_H3000_pitchrate2degs.json",
        ["linearize", A310, *SIX, *_c(V="200", H="3000", pitch_rate="2deg/s"), "--json"],
        "stdout",
    ),
    (
        "linearize_a310_Mach078_H10000.json",
        ["linearize", A310, *_c(Mach="0.78", H="10000"), "--json"],
        "stdout",
    ),
    (
        "linearize_f16_V502fts_H0.json",
        ["linearize", F16, *_c(V="502ft/s", H="0"), "--json"],
        "stdout",
    ),
    (
        "linearize_f16_V325fts_H30000ft_phi30deg.json",
        ["linearize", F16, *_c(V="325ft/s", H="30000ft", phi="30deg"), "--json"],
        "stdout",
    ),
    (
        "trim_f16_V502fts_H10000ft.json",
        ["trim", F16, *_c(V="502ft/s", H="10000ft"), "--json"],
        "stdout",
    ),
    (
        "report_a310_6dof_V200_H3000_phi30deg.json",
        _report(A310, *SIX, *_c(V="200", H="3000", phi="30deg")),
        "report.json",
    ),
    ("report_f16_V502fts_H0.json", _report(F16, *_c(V="502ft/s", H="0")), "report.json"),
    # report --format json (report.json of the --out folder)
    ("report_a310_V250_H4000.json", _report(A310, *_c(V="250", H="4000")), "report.json"),
    (
        "report_mirage_V250_H4000_IV_A_Cmalphadot0.json",
        _report(
            MIRAGE,
            *_c(V="250", H="4000"),
            "--class",
            "IV",
            "--category",
            "A",
            "--set",
            "aero.Cm.alphadot=0",
        ),
        "report.json",
    ),
    ("report_vant_V33_H30.json", _report(VANT, *_c(V="33", H="30")), "report.json"),
    (
        "report_a310_V200_H0_gamma3deg.json",
        _report(A310, *_c(V="200", H="0", gamma="3deg")),
        "report.json",
    ),
    # trim --json
    ("trim_a310_V250_H4000.json", ["trim", A310, *_c(V="250", H="4000"), "--json"], "stdout"),
    ("trim_vant_V30_H0.json", ["trim", VANT, *_c(V="30", H="0"), "--json"], "stdout"),
    # studies (the table as CSV, and the summary with the failures grouped by reason)
    (
        "study_small.csv",
        ["study", "tests/golden/study_small.yaml", "--out", "{out}"],
        "results.csv",
    ),
    (
        "study_small.summary.json",
        ["study", "tests/golden/study_small.yaml", "--out", "{out}"],
        "summary.json",
    ),
    (
        "study_a310_6dof_turns.csv",
        ["study", "tests/golden/study_a310_6dof_turns.yaml", "--out", "{out}"],
        "results.csv",
    ),
    (
        "study_mirage_samples.csv",
        ["study", "tests/golden/study_mirage_samples.yaml", "--out", "{out}"],
        "results.csv",
    ),
    (
        "study_mirage_samples.summary.json",
        ["study", "tests/golden/study_mirage_samples.yaml", "--out", "{out}"],
        "summary.json",
    ),
    # the imported JSBSim decks (aircraft/jsbsim/) at their acceptance conditions: every
    # deck's trim and linearization, and the 737's and the f16's trim alone
    *(
        (
            f"linearize_jsbsim_{a}_{_tag(c)}.json",
            ["linearize", f"aircraft/jsbsim/{a}.yaml", *_c(**c), "--json"],
            "stdout",
        )
        for a, c in JSBSIM_DECKS.items()
    ),
    *(
        (
            f"trim_jsbsim_{a}_{_tag(JSBSIM_DECKS[a])}.json",
            ["trim", f"aircraft/jsbsim/{a}.yaml", *_c(**JSBSIM_DECKS[a]), "--json"],
            "stdout",
        )
        for a in ("737", "f16")
    ),
]


def run(argv: list[str], out_dir: str) -> tuple[int, str, str]:
    """``symflight.cli.main(argv)`` in process ({out} -> ``out_dir``): status, stdout, stderr."""
    from symflight.cli import main

    argv = [out_dir if a == "{out}" else a for a in argv]
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(argv)
    return code, stdout.getvalue(), stderr.getvalue()


def _git(folder: Path, *args: str) -> str | None:
    try:
        done = subprocess.run(
            ["git", "-C", str(folder), *args], capture_output=True, text=True, check=True
        )
    except (OSError, subprocess.CalledProcessError):
        return None
    return done.stdout.strip()


def _provenance(root: Path) -> dict[str, object]:
    import casadi
    import numpy

    import symflight

    code = Path(symflight.__file__).resolve().parent
    dirty = _git(code, "status", "--porcelain", "--", ".")
    decks_dirty = _git(root, "status", "--porcelain", "--", "aircraft")
    return {
        "symflight": symflight.__version__,
        "code": str(code),
        "code_commit": _git(code, "rev-parse", "HEAD"),
        "code_modified": bool(dirty) if dirty is not None else None,
        "decks": str(root / "aircraft"),
        "decks_commit": _git(root, "rev-parse", "HEAD"),
        "decks_modified": bool(decks_dirty) if decks_dirty is not None else None,
        "python": platform.python_version(),
        "casadi": casadi.__version__,
        "numpy": numpy.__version__,
        "machine": platform.machine(),
    }


def _kept_entries(out: Path, only: list[str] | None) -> dict[str, dict]:
    """With ``--only``: the MANIFEST entries (of ``out``) of the files *not* regenerated,
    by file name, and under ``""`` the manifest's own provenance; without it, nothing."""
    if not only:
        return {}
    unknown = [p for p in only if not any(fnmatch.fnmatch(e[0], p) for e in ENTRIES)]
    if unknown:
        raise SystemExit(f"--only: no entry matches {', '.join(unknown)}")
    path = out / "MANIFEST.json"
    manifest = json.loads(path.read_text(encoding="utf-8")) if path.is_file() else {}
    old = {e["file"]: e for e in manifest.get("entries", [])}
    kept = {"": {"generated_with": manifest.get("generated_with")}}
    for name, _, _ in ENTRIES:
        if any(fnmatch.fnmatch(name, p) for p in only):
            continue
        if name not in old:
            raise SystemExit(f"--only: {name} is not in {path} yet: regenerate it too")
        kept[name] = old[name]
    return kept


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description="Regenerate the golden files of tests/test_golden.py (only on purpose: "
        "they become the truth the tests compare against)."
    )
    parser.add_argument(
        "--root",
        type=Path,
        default=REPO,
        help="checkout whose aircraft/ decks are used (default: this one)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=HERE,
        help="where to write the golden files and MANIFEST.json (default: this folder)",
    )
    parser.add_argument(
        "--only",
        nargs="+",
        metavar="NAME",
        help="regenerate only these golden files (names or glob patterns, e.g. "
        "'*_jsbsim_*'); the others and their MANIFEST entries (read from --out) are kept, "
        "and each regenerated entry records its own provenance",
    )
    args = parser.parse_args(argv)
    root = args.root.resolve()
    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)

    os.environ.setdefault("MPLBACKEND", "Agg")
    scratch = Path(tempfile.mkdtemp(prefix="symflight-golden-"))
    # compiled study Functions go to a fresh cache, never ~/.cache (same numbers either way)
    os.environ["SYMFLIGHT_CACHE_DIR"] = str(scratch / "cache")
    import symflight

    provenance = _provenance(root)
    print(
        f"code:  {provenance['code']} (commit {provenance['code_commit']}"
        f"{', MODIFIED' if provenance['code_modified'] else ''})"
    )
    print(f"decks: {provenance['decks']}{' (MODIFIED)' if provenance['decks_modified'] else ''}")
    if not Path(symflight.__file__).resolve().is_relative_to(root):
        print(f"note: symflight is imported from outside --root {root}", file=sys.stderr)

    work = scratch / "work"
    (work / "tests" / "golden").mkdir(parents=True)
    (work / "aircraft").symlink_to(root / "aircraft", target_is_directory=True)
    for study in HERE.glob("*.yaml"):
        shutil.copy2(study, work / "tests" / "golden" / study.name)

    entries = []
    kept = _kept_entries(out, args.only)
    cwd = os.getcwd()
    runs: dict[tuple[str, ...], tuple[int, str, Path]] = {}
    try:
        os.chdir(work)
        for number, (name, command, output) in enumerate(ENTRIES):
            if name in kept:
                entries.append(kept[name])
                continue
            key = tuple(command)
            if key not in runs:
                folder = scratch / f"out-{number}"
                code, stdout, stderr = run(command, str(folder))
                if code != 0:
                    raise SystemExit(f"{name}: exit status {code}\n{stderr}")
                runs[key] = (code, stdout, folder)
            code, stdout, folder = runs[key]
            target = out / name
            if output == "stdout":
                target.write_text(stdout, encoding="utf-8")
            else:
                shutil.copyfile(folder / output, target)
            entry = {"file": name, "argv": command, "output": output, "exit_code": code}
            if args.only:
                entry["generated_with"] = provenance
            entries.append(entry)
            print(f"  {name}")
    finally:
        os.chdir(cwd)
        shutil.rmtree(scratch, ignore_errors=True)

    manifest = {
        "about": "Golden files of tests/test_golden.py: each is the output of `symflight "
        "<argv>` run from the repository root ({out}: a fresh --out folder; output: stdout "
        "or the file of that folder that is stored). Written by regenerate.py -- run it "
        "only on purpose.",
        "generated_with": kept.get("", {}).get("generated_with") or provenance,
        "entries": entries,
    }
    with open(out / "MANIFEST.json", "w", encoding="utf-8") as f:
        json.dump(manifest, f, indent=2, ensure_ascii=False)
        f.write("\n")
    written = len(entries) - len(kept.keys() - {""})
    print(f"wrote {written} golden files and MANIFEST.json to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
