"""``symflight study``: files, summary, progress, resume after kill -9, processes, Dask."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pyarrow.parquet as pq
import pytest

from symflight.cli import main


def write_study(tmp_path, body: str, name: str = "s.yaml"):
    from conftest import ROOT

    path = tmp_path / name
    path.write_text(
        f"aircraft: {ROOT / 'aircraft' / 'a310.yaml'}\n" + textwrap.dedent(body).lstrip()
    )
    return path


SMALL = """
    grid:
      V: {from: 100, to: 300, num: 41}
      H: [0, 6000, 11000]
    plots:
      - {y: short_period.wn, x: V, series: H}
      - {y: [short_period.zeta, approx.short_period.zeta], x: V, where: {H: 6 km}}
    table: both
    chunk: 30
"""


def test_study_command_writes_table_plots_summary(tmp_path, capsys):
    path = write_study(tmp_path, SMALL)
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out), "--workers", "1"]) == 0
    printed = capsys.readouterr()
    assert "123 points" in printed.out and "needs throttle > max 1" in printed.out
    assert "study: 123/123 points (100 %)" in printed.err  # plain progress lines, no TTY
    table = pq.read_table(out / "results.parquet")
    assert table.num_rows == 123
    assert table.column("point").to_pylist() == list(range(123))
    assert table.schema.field("V").metadata[b"unit"] == b"m/s"
    assert table.schema.field("short_period.wn").metadata[b"unit"] == b"rad/s"
    status = table.column("status").to_pylist()
    reasons = table.column("reason").to_pylist()
    assert all((s == "ok") == (r == "") for s, r in zip(status, reasons, strict=True))
    assert (out / "results.csv").read_text().splitlines()[0].startswith("point,V,H,gamma,")
    summary = json.loads((out / "summary.json").read_text())
    assert summary["points"] == 123 and summary["converged"] + summary["failed"] == 123
    assert summary["failed"] == sum(summary["reasons"].values())
    for plot in summary["plots"]:
        assert os.path.getsize(plot) > 10_000
    assert not (out / "chunks").exists()  # merged into the table
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")]
    # resume of a finished study recomputes nothing and gives the same table
    assert main(["study", str(path), "--out", str(out), "--resume"]) == 0
    assert pq.read_table(out / "results.parquet").equals(table)


def test_bad_study_is_one_line_exit_2(tmp_path, capsys):
    path = write_study(tmp_path, "grid: {V: {from: 1, to: 2, num: abc}, H: [0]}\n")
    assert main(["study", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"symflight: error: {path}:2 grid.V.num: expected a whole number, found 'abc'"
    assert main(["study", str(write_study(tmp_path, SMALL, "t.yaml")), "--workers", "0"]) == 2


def test_resume_refuses_another_study(tmp_path, capsys):
    out = tmp_path / "out"
    a = write_study(tmp_path, "grid: {V: [200, 250], H: [0]}\n", "a.yaml")
    b = write_study(tmp_path, "grid: {V: [200, 260], H: [0]}\n", "b.yaml")
    assert main(["study", str(a), "--out", str(out)]) == 0
    assert main(["study", str(b), "--out", str(out), "--resume"]) == 2
    assert "holds the results of a different study" in capsys.readouterr().err


KILLED = """
    grid:
      V: {from: 100, to: 300, num: 100}
      H: {from: 0, to: 11000, num: 45}
    outputs: [trim, linear, modes, approximations, flying_qualities]
    chunk: 45
"""


def test_resume_after_kill_9_equals_uninterrupted_run(tmp_path):
    path = write_study(tmp_path, KILLED)
    out = tmp_path / "killed"
    n_chunks = 100
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "symflight",
            "study",
            str(path),
            "--out",
            str(out),
            "--workers",
            "2",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    chunks = out / "chunks"
    deadline = time.monotonic() + 60
    seen = 0
    while time.monotonic() < deadline and proc.poll() is None:
        if chunks.is_dir():
            seen = len([p for p in chunks.iterdir() if p.name.startswith("chunk-")])
            if seen >= 4:
                break
        time.sleep(0.002)
    os.killpg(proc.pid, signal.SIGKILL)  # the process and its workers, at once
    proc.wait()
    assert 4 <= seen < n_chunks, seen
    assert not (out / "results.parquet").exists()
    kept = len([p for p in chunks.iterdir() if p.name.startswith("chunk-")])
    assert kept < n_chunks
    assert main(["study", str(path), "--out", str(out), "--resume"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["computed"] == 4500 - 45 * kept  # only the missing chunks
    whole = tmp_path / "whole"
    assert main(["study", str(path), "--out", str(whole), "--workers", "1"]) == 0
    resumed = pq.read_table(out / "results.parquet")
    fresh = pq.read_table(whole / "results.parquet")
    assert resumed.column("point").to_pylist() == list(range(4500))  # none missing, no dupes
    assert resumed.equals(fresh)


def test_processes_give_the_same_table(tmp_path):
    path = write_study(tmp_path, SMALL.replace("table: both", "table: parquet"))
    assert main(["study", str(path), "--out", str(tmp_path / "one"), "--workers", "1"]) == 0
    assert main(["study", str(path), "--out", str(tmp_path / "two"), "--workers", "2"]) == 0
    one = pq.read_table(tmp_path / "one" / "results.parquet")
    two = pq.read_table(tmp_path / "two" / "results.parquet")
    assert one.equals(two)


def test_dask_local_cluster_gives_the_same_table(tmp_path):
    distributed = pytest.importorskip("distributed")
    path = write_study(tmp_path, SMALL.replace("table: both", "table: parquet"))
    assert main(["study", str(path), "--out", str(tmp_path / "local"), "--workers", "1"]) == 0
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        address = cluster.scheduler_address
        assert (
            main(["study", str(path), "--out", str(tmp_path / "dask"), "--scheduler", address]) == 0
        )
    local = pq.read_table(tmp_path / "local" / "results.parquet")
    remote = pq.read_table(tmp_path / "dask" / "results.parquet")
    assert local.equals(remote)
    summary = json.loads((tmp_path / "dask" / "summary.json").read_text())
    assert summary["workers"].startswith("Dask scheduler tcp://")


def test_monte_carlo_and_cases(tmp_path):
    path = write_study(
        tmp_path,
        """
        cases:
          - {name: cruise, V: 240, H: 9000}
          - {name: approach, V: 80 m/s, H: 0, mass.m: 100 t}
        samples:
          num: 40
          seed: 3
          vary:
            aero.Cm.alpha: {dist: normal, rel: 15 %}
            aero.Cm.q: {dist: uniform, rel: 30 %}
        table: csv
        plots:
          - {x: short_period.zeta, kind: hist, series: case}
    """,
    )
    out = tmp_path / "mc"
    assert main(["study", str(path), "--out", str(out)]) == 0
    import pyarrow.csv as pcsv

    table = pcsv.read_csv(out / "results.csv")
    assert table.num_rows == 80
    assert set(table.column("case").to_pylist()) == {"cruise", "approach"}
    cm = np.array(table.column("aero.Cm.alpha").to_pylist())
    assert len(np.unique(cm)) == 40 and np.all(cm < 0)
    assert (out / "hist-short_period.zeta-by-case.png").exists()


def test_dask_worker_killed_mid_study_costs_only_its_chunks(tmp_path):
    """A Dask worker killed in the middle of a study: the scheduler reruns its chunks on
    the other worker (or its restarted self) and the table has every point exactly once."""
    distributed = pytest.importorskip("distributed")
    import signal
    import threading
    import time

    body = SMALL.replace("table: both", "table: parquet").replace("chunk: 30", "chunk: 1")
    path = write_study(tmp_path, body)
    assert main(["study", str(path), "--out", str(tmp_path / "local"), "--workers", "1"]) == 0
    out = tmp_path / "dask"
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        pids = client.run(os.getpid)
        result = {}
        argv = ["study", str(path), "--out", str(out), "--scheduler", cluster.scheduler_address]
        runner = threading.Thread(target=lambda: result.setdefault("code", main(argv)))
        runner.start()
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len(list(out.glob("chunks/*.arrow"))) < 5:
            time.sleep(0.005)
        killed_mid_study = len(list(out.glob("chunks/*.arrow"))) < 123
        os.kill(next(iter(pids.values())), signal.SIGKILL)
        runner.join(120)
    assert result.get("code") == 0 and killed_mid_study
    local = pq.read_table(tmp_path / "local" / "results.parquet")
    remote = pq.read_table(out / "results.parquet")
    assert remote.num_rows == 123 and sorted(remote.column("point").to_pylist()) == list(range(123))
    assert local.equals(remote)


def _free_port() -> int:
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _dask(*args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )


def test_dask_scheduler_restarted_mid_study_costs_only_the_lost_chunks(tmp_path):
    """The Dask scheduler killed (SIGKILL) in the middle of a study and started again at the
    same address, with new workers: the client reconnects, the chunks not yet delivered
    run again, and the table has every point exactly once (equal to a local run)."""
    pytest.importorskip("distributed")
    import threading

    body = SMALL.replace("table: both", "table: parquet").replace("chunk: 30", "chunk: 1")
    path = write_study(tmp_path, body)
    assert main(["study", str(path), "--out", str(tmp_path / "local"), "--workers", "1"]) == 0
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    scheduler_args = ("distributed.cli.dask_scheduler", "--host", "127.0.0.1")
    scheduler_args += ("--port", str(port), "--no-dashboard")
    worker_args = ("distributed.cli.dask_worker", address, "--nworkers", "2")
    worker_args += ("--nthreads", "1", "--no-dashboard")
    procs = [_dask(*scheduler_args)]
    procs.append(_dask(*worker_args))
    out = tmp_path / "dask"
    result: dict[str, int] = {}
    try:
        from distributed import Client

        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        argv = ["study", str(path), "--out", str(out), "--scheduler", address]
        runner = threading.Thread(target=lambda: result.setdefault("code", main(argv)))
        runner.start()
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len(list(out.glob("chunks/*.arrow"))) < 5:
            time.sleep(0.005)
        procs[0].kill()
        procs[0].wait()
        written_before = len(list(out.glob("chunks/*.arrow")))
        procs.append(_dask(*scheduler_args))
        procs.append(_dask(*worker_args))
        runner.join(180)
    finally:
        for proc in procs:
            proc.kill()
            proc.wait()
    assert result.get("code") == 0 and 5 <= written_before < 123
    local = pq.read_table(tmp_path / "local" / "results.parquet")
    remote = pq.read_table(out / "results.parquet")
    assert remote.num_rows == 123 and sorted(remote.column("point").to_pylist()) == list(range(123))
    assert local.equals(remote)


# --------------------------------------------------------------------------- the plots
def _plot_data(plan, out):
    """The study's table as the plots get it: ``{column: array}`` and the SI units."""
    from symflight.study.columns import column_units

    table = pq.read_table(out / "results.parquet")
    data = {
        n: np.asarray(table.column(n).to_numpy(zero_copy_only=False)) for n in table.schema.names
    }
    return data, column_units(plan)


F16_FT = """
    aircraft: {deck}
    grid:
      V: {{from: 400 ft/s, to: 600 ft/s, num: 3}}
      H: [0 ft, 10000 ft]
    outputs: [trim, modes, flying_qualities]
    plots:
      - {{y: dutch_roll.zeta, x: V, series: H}}
      - {{y: fq.dutch_roll, x: V, series: H, kind: scatter}}
      - {{y: dutch_roll.zeta, x: V, series: H, xunit: m/s}}
"""


@pytest.fixture(scope="module")
def f16_ft(tmp_path_factory):
    """A small F-16 study written in ft and ft/s, run once: (plan, data, units)."""
    from conftest import ROOT

    from symflight.study.schema import load_study

    folder = tmp_path_factory.mktemp("f16-ft")
    path = folder / "f16.yaml"
    path.write_text(textwrap.dedent(F16_FT.format(deck=ROOT / "aircraft" / "f16.yaml")))
    out = folder / "out"
    assert main(["study", str(path), "--out", str(out)]) == 0
    plan = load_study(path)
    return (plan, *_plot_data(plan, out))


def test_plots_are_in_the_units_the_study_is_written_in(f16_ft):
    """The F-16 study in ft and ft/s is plotted in ft/s, its altitudes listed in ft."""
    from symflight.study.plots import plot_figure, shown_units

    plan, data, units = f16_ft
    assert plan.display_units == {"V": "ft/s", "H": "ft"}
    assert shown_units(plan, plan.plots[2]) == {"V": "m/s", "H": "ft"}
    ax = plot_figure(plan, plan.plots[0], data, units).axes[0]
    assert ax.get_xlabel().endswith("[ft/s]")
    for line in ax.get_lines():
        np.testing.assert_allclose(line.get_xdata(), [400.0, 500.0, 600.0], rtol=1e-12)
    legend = ax.get_legend()
    assert legend.get_title().get_text().endswith("[ft]")
    assert [t.get_text() for t in legend.get_texts()] == ["0", "10000"]
    ax = plot_figure(plan, plan.plots[2], data, units).axes[0]
    assert ax.get_xlabel().endswith("[m/s]")
    np.testing.assert_allclose(ax.get_lines()[0].get_xdata(), [121.92, 152.4, 182.88], rtol=1e-12)


def test_levels_are_drawn_at_their_whole_values(f16_ft):
    """No jitter on a Level axis: every point at its Level, the series as nested bars."""
    from symflight.study.plots import plot_figure

    plan, data, units = f16_ft
    ax = plot_figure(plan, plan.plots[1], data, units).axes[0]
    assert units["fq.dutch_roll"] == "Level"
    collections = ax.collections
    assert len(collections) == 2  # one a series (altitude)
    sizes = [float(c.get_sizes()[0]) for c in collections]
    assert sizes[0] > sizes[1]  # the first behind, taller
    for c, height in zip(collections, (0.0, 3048.0), strict=True):
        rows = np.isclose(data["H"], height) & (data["status"] == "ok")
        levels = np.sort(data["fq.dutch_roll"][rows].astype(float))
        y = np.sort(c.get_offsets()[:, 1].compressed())
        np.testing.assert_array_equal(y, levels)  # exactly the Levels
        assert set(y) <= {1.0, 2.0, 3.0, 4.0}
    assert [t.get_text() for t in ax.get_yticklabels()] == [
        "Level 1",
        "Level 2",
        "Level 3",
        "worse",
    ]


def test_deck_number_axes_carry_their_unit(tmp_path):
    from symflight.study.plots import plot_figure
    from symflight.study.schema import load_study

    path = write_study(
        tmp_path,
        """
        grid:
          aero.Cm.alpha: [-0.025 /deg, -0.02 /deg]
          aero.Cm.q: [-10, -7.5]
          V: [200, 250]
        condition: {H: 4000}
        outputs: [trim, modes]
        plots:
          - {y: short_period.zeta, x: aero.Cm.alpha, series: V, kind: scatter}
          - {y: short_period.zeta, x: aero.Cm.alpha, series: V, xunit: 1/rad}
          - {y: short_period.zeta, x: aero.Cm.q, series: V}
        """,
    )
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out)]) == 0
    plan = load_study(path)
    assert plan.input_units["aero.Cm.alpha"] == "1/rad"
    assert plan.display_units == {"aero.Cm.alpha": "/deg"}
    data, units = _plot_data(plan, out)
    ax = plot_figure(plan, plan.plots[0], data, units).axes[0]
    assert ax.get_xlabel() == "aero.Cm.alpha [/deg]"
    x = np.sort(np.concatenate([c.get_offsets()[:, 0] for c in ax.collections]))
    np.testing.assert_allclose(x, [-0.025] * 4 + [-0.02] * 4, rtol=1e-12)
    ax = plot_figure(plan, plan.plots[1], data, units).axes[0]
    assert ax.get_xlabel() == "aero.Cm.alpha [1/rad]"
    np.testing.assert_allclose(
        np.sort(ax.get_lines()[0].get_xdata()), [-0.025 * 180 / np.pi, -0.02 * 180 / np.pi]
    )
    # aero.Cm.q is per q̂ = q·c/2V: a number
    ax = plot_figure(plan, plan.plots[2], data, units).axes[0]
    assert ax.get_xlabel() == "aero.Cm.q [-]"


def test_written_units():
    from symflight.study.schema import written_units

    si = {"V": "m/s", "H": "m", "aero.Cm.alpha": "1/rad", "throttle": "-"}
    assert written_units(
        {"V": {"from": "300 ft/s", "to": "900 ft/s", "num": 3}, "H": ["0 ft", 3000]},
        [{"aero.Cm.alpha": "-0.02 /deg"}, {"aero.Cm.alpha": -1.2}],
        {"throttle": "80 %"},
        si,
    ) == {"V": "ft/s", "H": "ft", "aero.Cm.alpha": "/deg"}
    # two units, bare numbers only, a unit of another kind: SI
    assert written_units({"V": ["300 ft/s", "100 kt"], "H": [0, 1000]}, [], {}, si) == {}
    assert written_units({"V": ["300 s"]}, [], {}, si) == {}


@pytest.mark.parametrize(
    ("plot", "message"),
    [
        (
            "{kind: hist, y: trim.alpha}",
            "s.yaml:6 plots[0].x: missing required key: a histogram counts the column given as "
            "x (found y: 'trim.alpha'; write x: 'trim.alpha' instead)",
        ),
        (
            "{kind: hist}",
            "s.yaml:6 plots[0].x: missing required key: a histogram counts the column given as x",
        ),
        (
            "{kind: hist, x: trim.alpha, y: V}",
            "s.yaml:6 plots[0].y: a histogram counts only x (trim.alpha); remove y, or plot y "
            "against x with kind: line or scatter",
        ),
        (
            "{y: trim.alpha}",
            "s.yaml:6 plots[0].x: missing required key (the column of the horizontal axis)",
        ),
        ("{x: V}", "s.yaml:6 plots[0].y: missing required key (a column or a list of columns)"),
    ],
)
def test_plot_spec_messages(tmp_path, capsys, plot, message):
    path = write_study(
        tmp_path,
        f"""
        grid: {{V: [200, 250]}}
        condition: {{H: 4000}}
        outputs: [trim]
        plots:
          - {plot}
        """,
    )
    assert main(["study", str(path), "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == f"symflight: error: {path.parent / message}\n"


def test_summary_groups_as_parsing_each_reason():
    """The summary, grouping rows on codes into their distinct texts, counts what parsing
    each row's reason counts: groups in the order of their first row, ranges of the values
    needed (from the needs.* columns, in degrees for angles, else the reason's numbers)."""
    import math
    from collections import Counter

    import pyarrow as pa

    from symflight.study.runner import Summary, reason_group
    from symflight.study.storage import from_buffers, string_array, text_codes, to_numpy

    rng = np.random.default_rng(3)
    n = 500
    texts = np.array(
        [
            "",
            "needs throttle 1.28 (max 1)",
            "needs throttle 1.5 (max 1)",
            "needs alpha 24.1° (limit 20°); needs throttle 1.3 (max 1)",
            "needs throttle -0.5 (min 0)",
            "Newton did not converge",
            None,
            "héllo",
        ],
        dtype=object,
    )
    reason = texts[rng.integers(0, len(texts), n)]
    status = np.where(reason == "", "ok", "failed").astype(object)
    method = np.where(rng.random(n) < 0.8, "newton", "ipopt").astype(object)
    needs_t = rng.uniform(1, 2, n)
    t = pa.Table.from_arrays(
        [
            string_array(status),
            string_array(method),
            string_array(reason),
            from_buffers(pa.float64(), needs_t),
        ],
        names=["status", "method", "reason", "needs.throttle"],
    )
    # the codes give each row's text back, in the order of first rows
    codes, distinct = text_codes(t.column("reason"))
    assert [distinct[c] for c in codes] == list(reason)
    assert distinct == list(dict.fromkeys(reason))
    rows = np.flatnonzero(status != "ok")
    codes, distinct = text_codes(t.column("reason"), rows)
    assert [distinct[c] for c in codes] == list(reason[rows])
    s = Summary("s", "a", shown={"throttle": 1.0, "alpha": math.degrees(1.0)})
    s.consume(t.slice(0, 200))
    s.consume(t.slice(200))
    # the reference: each failed row's reason parsed, in row order
    assert s.points == n and s.converged == int(np.count_nonzero(status == "ok"))
    assert s.methods == Counter(method[status == "ok"].tolist())
    assert list(s.methods) == list(dict.fromkeys(method[status == "ok"]))
    want_counts, want_needed = {}, {}
    for k in rows:
        group, named = reason_group(reason[k] or "")
        want_counts[group] = want_counts.get(group, 0) + 1
        for name, value in named.items():
            v = needs_t[k] if name == "throttle" else value
            lo_hi = want_needed.setdefault(group, {}).setdefault(name, [v, v])
            lo_hi[0], lo_hi[1] = min(lo_hi[0], v), max(lo_hi[1], v)
    assert list(s.reasons.items()) == list(want_counts.items())
    assert s.needed == want_needed
    assert to_numpy(t.column("needs.throttle")).tolist() == needs_t.tolist()


def test_default_workers_follow_the_idle_cores(monkeypatch):
    """Without --workers: one process below 20 000 points; above, one per idle core (the
    cores less the other processes running now, from /proc/loadavg), at least one."""
    from symflight.study import runner

    monkeypatch.setattr(runner.os, "sched_getaffinity", lambda pid: {0, 1, 2, 3}, raising=False)
    for running, want in ((1, 4), (2, 3), (4, 1), (9, 1)):
        monkeypatch.setattr(runner, "_running_others", lambda r=running: r - 1)
        assert runner.default_workers(100_000) == want, running
        assert runner.default_workers(19_999) == 1
    monkeypatch.undo()
    assert 0 <= runner._running_others() < 10_000  # (this process is not counted)
