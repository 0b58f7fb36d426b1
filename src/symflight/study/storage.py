"""The study's files: finished chunks, the manifest, the results table.

Every file is written to a temporary name in the same folder, flushed to disk
(``fsync``) and moved into place with ``os.replace``: a file under its final name
is always complete.  A chunk file holds the rows of one chunk of points (Arrow IPC);
the results table (Parquet and/or CSV) is assembled from them, streaming, so memory
stays at one chunk.
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import StudyError

__all__ = [
    "Store",
    "atomic_write",
    "arrow",
    "lock_folder",
    "cannot_write",
    "release_inherited_locks",
    "LOCK",
]


def arrow() -> Any:
    """pyarrow, with a clear message when the study extra is not installed."""
    try:
        import pyarrow
        import pyarrow.csv  # noqa: F401
        import pyarrow.ipc  # noqa: F401
        import pyarrow.parquet  # noqa: F401
    except ImportError:  # pragma: no cover - depends on the environment
        raise StudyError(
            "symflight study", "", "needs pyarrow: pip install 'symflight[study]'"
        ) from None
    return pyarrow


@contextlib.contextmanager
def atomic_write(path: Path, mode: str = "wb") -> Iterator[Any]:
    """Write ``path`` through a temporary file, fsync and ``os.replace``."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, mode) as stream:
            yield stream
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    _sync_dir(path.parent)


def _sync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - e.g. Windows
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


#: held (``flock``) while a run writes a study's folder; holds the writer's process id
LOCK = ".symflight.lock"


@contextlib.contextmanager
def lock_folder(out: str | os.PathLike[str]) -> Iterator[None]:
    """Hold the output folder ``out`` for this run (creating it): a second run on it
    refuses in one line.

    The lock is an ``flock`` on ``out/.symflight.lock``, so that it ends with the process
    that holds it (``kill -9`` included) and never needs cleaning up by hand.

    Raises
    ------
    StudyError
        Another run holds the folder, or the folder cannot be created or written.
    """
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd = _locked(out / LOCK)
    except OSError as exc:
        raise cannot_write(out, exc) from None
    if fd is None:
        raise StudyError(
            "--out",
            "",
            f"{out} is being written by another symflight study ({_holder(out / LOCK)}); "
            "wait for it to end or choose another --out",
        )
    _HELD.add(fd)
    try:
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        yield
    finally:
        _HELD.discard(fd)
        with contextlib.suppress(OSError):
            os.unlink(out / LOCK)
        os.close(fd)


#: descriptors of the folder locks this process holds
_HELD: set[int] = set()


def release_inherited_locks() -> None:
    """In a forked worker: close the folder-lock descriptors inherited from the parent.

    An ``flock`` lasts while any descriptor of it is open, so a worker that kept its copy
    would hold the folder after its parent was killed, until the worker itself ended; the
    parent's own descriptor keeps the lock.
    """
    for fd in list(_HELD):
        with contextlib.suppress(OSError):
            os.close(fd)
    _HELD.clear()


def cannot_write(out: Path, exc: OSError) -> StudyError:
    """The one-line error of a file of the output folder ``out`` that cannot be written."""
    name = exc.filename if exc.filename is not None else out
    return StudyError("--out", "", f"cannot write {name}: {exc.strerror or exc}")


def _locked(path: Path) -> int | None:
    """A descriptor of ``path`` holding an exclusive ``flock``, or None if another process
    holds it (without ``fcntl``, e.g. on Windows, there is no lock)."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        return os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    for _ in range(10):
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            return None
        try:
            same = os.fstat(fd).st_ino == os.stat(path).st_ino
        except FileNotFoundError:
            same = False
        if same:  # not a file that the run before unlinked as we opened it
            return fd
        os.close(fd)
    raise BlockingIOError(f"cannot lock {path}")  # pragma: no cover - a lock race 10 times


def _holder(path: Path) -> str:
    """``process 1234``, as the lock file says, for messages."""
    try:
        pid = path.read_text(encoding="ascii").strip()
    except (OSError, UnicodeDecodeError):
        pid = ""
    return f"process {pid}" if pid.isdigit() else "another process"


def _kind(name: str, unit: str) -> str:
    if name in ("point", "sample"):
        return "int"
    if name == "case":
        return "case"
    if name in ("status", "reason", "method"):
        return "str"
    if unit == "Level":
        return "level"
    if name.endswith((".stable", ".oscillatory")):
        return "bool"
    return "float"


class Store:
    """The output folder of one study."""

    MANIFEST = "study.json"

    def __init__(self, out: str | os.PathLike[str], units: dict[str, str], meta: dict[str, Any]):
        self.out = Path(out)
        self.chunks = self.out / "chunks"
        self.units = units
        self.meta = meta

    # ------------------------------------------------------------------ manifest
    def read_manifest(self) -> dict[str, Any] | None:
        try:
            with open(self.out / self.MANIFEST, encoding="utf-8") as stream:
                return json.load(stream)
        except (OSError, ValueError):
            return None

    def write_manifest(self, **extra: Any) -> None:
        self.out.mkdir(parents=True, exist_ok=True)
        doc = {**self.meta, "columns": self.units, **extra}
        with atomic_write(self.out / self.MANIFEST, "w") as stream:
            json.dump(doc, stream, indent=1)

    # ------------------------------------------------------------------ chunks
    def chunk_path(self, k: int) -> Path:
        return self.chunks / f"chunk-{k:06d}.arrow"

    def schema(self, case_kind: str | None = None) -> Any:
        pa = arrow()
        fields = []
        for name, unit in self.units.items():
            kind = _kind(name, unit)
            if name == "case":
                typ = pa.string() if case_kind == "str" else pa.int64()
            else:
                typ = {
                    "int": pa.int64(),
                    "str": pa.string(),
                    "level": pa.int8(),
                    "bool": pa.bool_(),
                    "float": pa.float64(),
                }[kind]
            fields.append(pa.field(name, typ, metadata={"unit": unit}))
        return pa.schema(fields, metadata={"symflight.study": json.dumps(self.meta)})

    def table(self, cols: dict[str, np.ndarray]) -> Any:
        """The Arrow table of a chunk's columns (NaN and unassessed Levels as null)."""
        pa = arrow()
        case = cols.get("case")
        schema = self.schema("str" if case is not None and case.dtype == object else None)
        failed = cols["status"] != "ok"
        arrays = []
        for f in schema:
            v = cols[f.name]
            kind = _kind(f.name, self.units[f.name])
            if kind == "case":
                arrays.append(pa.array(list(v) if v.dtype == object else v, type=f.type))
            elif kind == "float":
                arrays.append(pa.array(v, type=f.type, mask=~np.isfinite(v)))
            elif kind == "level":
                arrays.append(pa.array(v.astype(np.int8), type=f.type, mask=v == 0))
            elif kind == "bool":
                arrays.append(pa.array(v, type=f.type, mask=failed))
            elif kind == "str" or f.type == pa.string():
                arrays.append(pa.array(list(v), type=pa.string()))
            else:
                arrays.append(pa.array(v, type=f.type))
        return pa.Table.from_arrays(arrays, schema=schema)

    def write_chunk(self, k: int, cols: dict[str, np.ndarray]) -> int:
        pa = arrow()
        self.chunks.mkdir(parents=True, exist_ok=True)
        table = self.table(cols)
        with atomic_write(self.chunk_path(k)) as stream:
            with pa.ipc.new_file(stream, table.schema) as writer:
                writer.write_table(table)
        return table.num_rows

    def read_chunk(self, k: int) -> Any:
        pa = arrow()
        with pa.memory_map(str(self.chunk_path(k))) as source:
            return pa.ipc.open_file(source).read_all()

    def done_chunks(self, plan: Any) -> set[int]:
        """Chunks already on disk and whole (right rows, right points)."""
        done: set[int] = set()
        if not self.chunks.is_dir():
            return done
        for path in self.chunks.iterdir():
            if path.name.startswith(".") and path.name.endswith(".tmp"):
                with contextlib.suppress(OSError):
                    path.unlink()  # left by an interrupted write; never a result
                continue
            if not (path.name.startswith("chunk-") and path.name.endswith(".arrow")):
                continue
            try:
                k = int(path.name[6:-6])
                start, stop = plan.chunk_range(k)
                table = self.read_chunk(k)
                points = table.column("point").to_numpy()
                if k < plan.n_chunks and np.array_equal(points, np.arange(start, stop)):
                    done.add(k)
                    continue
            except Exception:  # noqa: BLE001 - anything unreadable is recomputed
                pass
            with contextlib.suppress(OSError):
                path.unlink()
        return done

    def clear(self) -> None:
        """Remove the files of a previous run (ours only: its chunks, table, summary and
        the plots its manifest or summary lists)."""
        if self.chunks.is_dir():
            for path in self.chunks.iterdir():
                if path.name.startswith(("chunk-", ".chunk-")):
                    path.unlink()
        for name in self._previous_plots():
            with contextlib.suppress(FileNotFoundError):
                (self.out / name).unlink()
        for name in ("results.parquet", "results.csv", "summary.json", "summary.txt"):
            with contextlib.suppress(FileNotFoundError):
                (self.out / name).unlink()

    def _previous_plots(self) -> set[str]:
        """The PNG file names (in this folder) of the plots of the previous run."""
        names: list[Any] = list((self.read_manifest() or {}).get("plots") or [])
        try:
            with open(self.out / "summary.json", encoding="utf-8") as stream:
                names += list(json.load(stream).get("plots") or [])
        except (OSError, ValueError, AttributeError, TypeError):
            pass
        return {os.path.basename(n) for n in names if isinstance(n, str) and n.endswith(".png")} - {
            ""
        }

    def remove_chunks(self) -> None:
        if self.chunks.is_dir():
            for path in self.chunks.iterdir():
                if path.name.startswith("chunk-"):
                    path.unlink()
            with contextlib.suppress(OSError):
                self.chunks.rmdir()

    # ------------------------------------------------------------------ results
    def result_paths(self, table: str) -> list[Path]:
        kinds = {"parquet": ["parquet"], "csv": ["csv"], "both": ["parquet", "csv"]}[table]
        return [self.out / f"results.{k}" for k in kinds]

    def assemble(self, plan: Any, table: str, consumers: list[Any]) -> list[Path]:
        """Stream the chunks, in order, into the results table(s); feed ``consumers``."""
        pa = arrow()
        paths = self.result_paths(table)
        writers, streams, tmps = [], [], []
        try:
            schema = None
            for k in range(plan.n_chunks):
                t = self.read_chunk(k)
                if schema is None:
                    schema = t.schema
                    for path in paths:
                        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
                        stream = open(tmp, "wb")  # noqa: SIM115 - closed in finally
                        streams.append(stream)
                        tmps.append((tmp, path))
                        if path.suffix == ".parquet":
                            writers.append(pa.parquet.ParquetWriter(stream, schema))
                        else:
                            opts = pa.csv.WriteOptions(
                                quoting_style="needed", quoting_header="none"
                            )
                            writers.append(pa.csv.CSVWriter(stream, schema, write_options=opts))
                if not t.schema.equals(schema):
                    t = t.cast(schema)
                for w in writers:
                    w.write_table(t)
                for c in consumers:
                    c(t)
            for w in writers:
                w.close()
            for stream in streams:
                stream.flush()
                os.fsync(stream.fileno())
                stream.close()
            for tmp, path in tmps:
                os.replace(tmp, path)
            _sync_dir(self.out)
        finally:
            for stream in streams:
                if not stream.closed:
                    stream.close()
            for tmp, _ in tmps:
                with contextlib.suppress(OSError):
                    tmp.unlink()
        return paths

    def iter_results(self, table: str, columns: list[str]) -> Iterator[Any]:
        """Batches of the finished results table (for a study that is already complete)."""
        pa = arrow()
        path = self.result_paths(table)[0]
        if path.suffix == ".parquet":
            pf = pa.parquet.ParquetFile(path)
            for batch in pf.iter_batches(columns=columns):
                yield pa.Table.from_batches([batch])
        else:
            opts = pa.csv.ConvertOptions(include_columns=columns)
            reader = pa.csv.open_csv(path, convert_options=opts)
            for batch in reader:
                yield pa.Table.from_batches([batch])
