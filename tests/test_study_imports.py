"""What a study imports, and the Arrow columns it builds from (and reads back into) numpy
buffers: ``pyarrow.array`` and ``to_numpy`` import pandas whenever it is installed (about a
quarter of a second of a 10 000-point study), so a study uses neither."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
import textwrap

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from conftest import ROOT

from symflight.cli import main
from symflight.study import storage
from symflight.study.storage import Store, from_buffers, string_array, to_numpy

#: run in a fresh interpreter: a study, then its --resume (which reads the finished table
#: back), then which of the modules a study never needs were imported
PROBE = """
import json, sys
from symflight.cli import main
study, out = sys.argv[1], sys.argv[2]
codes = [main(["study", study, "--out", out]), main(["study", study, "--out", out, "--resume"])]
names = ("pandas", "numpy.ma", "pyarrow.compute", "symflight.report", "matplotlib")
print(json.dumps({"codes": codes, "imported": [m for m in names if m in sys.modules]}))
"""


def _study(tmp_path, body: str):
    path = tmp_path / "s.yaml"
    path.write_text(
        f"aircraft: {ROOT / 'aircraft' / 'a310.yaml'}\n" + textwrap.dedent(body).lstrip()
    )
    return path


@pytest.mark.skipif(importlib.util.find_spec("pandas") is None, reason="pandas not installed")
def test_a_study_never_imports_pandas_where_it_is_installed(tmp_path):
    path = _study(
        tmp_path,
        """
        grid: {V: [120, 200, 300], H: [0, 11000]}
        outputs: [trim, modes]
        table: both
        chunk: 4
        """,
    )
    done = subprocess.run(
        [sys.executable, "-c", PROBE, str(path), str(tmp_path / "out")],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr
    probe = json.loads(done.stdout.strip().splitlines()[-1])
    assert probe == {"codes": [0, 0], "imported": []}
    table = pq.ParquetFile(tmp_path / "out" / "results.parquet").read()
    assert table.column("status").to_pylist() == ["ok", "failed", "ok", "failed"] + ["failed"] * 2
    here = tmp_path / "here"  # (the same study in this process: the same table, bit for bit)
    assert main(["study", str(path), "--out", str(here)]) == 0
    assert table.equals(pq.ParquetFile(here / "results.parquet").read())
    csv = (tmp_path / "out" / "results.csv").read_text().splitlines()
    assert len(csv) == 7 and csv[0].startswith("point,V,H,gamma,status,reason,method,")


def test_columns_from_buffers_equal_pyarrows_own():
    """Every kind of column a study writes: the array built from buffers equals the one
    ``pyarrow.array`` builds, and reads back as ``to_numpy(zero_copy_only=False)`` does —
    whole and sliced (an offset into the buffers)."""
    rng = np.random.default_rng(7)
    n = 1000
    x = rng.normal(size=n)
    x[rng.random(n) < 0.2] = np.nan
    x[3] = np.inf
    finite = np.where(np.isfinite(x), x, 2.5)
    level = rng.integers(0, 5, n)
    flag, failed = rng.random(n) < 0.5, rng.random(n) < 0.3
    words = np.array(rng.choice(["ok", "", "needs α > 20°", "failed"], n), dtype=object)
    words[5] = None
    pairs = [
        (from_buffers(pa.float64(), x, np.isfinite(x)), pa.array(x, mask=~np.isfinite(x))),
        (from_buffers(pa.float64(), finite), pa.array(finite)),
        (from_buffers(pa.int64(), np.arange(n)), pa.array(np.arange(n), type=pa.int64())),
        (
            from_buffers(pa.int8(), level.astype(np.int8), level != 0),
            pa.array(level.astype(np.int8), type=pa.int8(), mask=level == 0),
        ),
        (from_buffers(pa.bool_(), flag, ~failed), pa.array(flag, mask=failed)),
        (from_buffers(pa.bool_(), flag), pa.array(flag)),
        (string_array(words), pa.array(list(words), type=pa.string())),
    ]
    for ours, theirs in pairs:
        assert ours.validate(full=True) is None and ours.equals(theirs), theirs.type
        for part in (ours, ours.slice(13), ours.slice(13, 7), ours.slice(n, 0)):
            got, want = to_numpy(part), part.to_numpy(zero_copy_only=False)
            assert got.dtype == want.dtype and got.shape == want.shape
            assert all(a == b or a != a and b != b for a, b in zip(got, want, strict=True))
    chunked = pa.chunked_array([pairs[0][0], pairs[0][0].slice(2, 5)])
    assert np.array_equal(to_numpy(chunked), chunked.to_numpy(), equal_nan=True)
    with pytest.raises(TypeError, match="no numpy conversion"):
        to_numpy(pa.array([1.5], type=pa.float32()))


def test_the_chunk_that_completes_the_table_has_no_file(tmp_path, monkeypatch):
    """A run of 3 chunks writes the files of the first 2 only (those serve --resume); the
    table is that of a run that wrote all 3 (kept with --resume), row for row."""
    body = """
        grid: {V: [150, 200, 250], H: [0, 3000]}
        outputs: [trim, modes]
        chunk: 2
        """
    path = _study(tmp_path, body)
    written: list[int] = []
    real = Store.write_chunk

    def spy(self, k, cols):
        written.append(k)
        return real(self, k, cols)

    monkeypatch.setattr(Store, "write_chunk", spy)
    out = tmp_path / "out"
    assert main(["study", str(path), "--out", str(out), "--workers", "1"]) == 0
    assert written == [0, 1] and not (out / "chunks").exists()
    # every chunk in its file: what --resume reads back gives the same table
    monkeypatch.setattr(storage.Results, "completes", lambda self, k: False)
    again = tmp_path / "again"
    assert main(["study", str(path), "--out", str(again), "--workers", "1"]) == 0
    assert written == [0, 1, 0, 1, 2]
    first = pq.ParquetFile(out / "results.parquet").read()
    assert first.num_rows == 6 and first.equals(pq.ParquetFile(again / "results.parquet").read())
