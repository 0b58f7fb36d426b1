"""The study's files: finished chunks, the manifest, the results table.

Every file is written to a temporary name in the same folder, flushed to disk
(``fsync``) and moved into place with ``os.replace``: a file under its final name
is always complete.  A chunk file holds the rows of one chunk of points (Arrow IPC);
the results table (Parquet and/or CSV) is written from them in chunk order while the
run goes on (:class:`Results`), so memory stays at a few chunks.

The chunk that completes the table (every other one is in it already) is written to the
table only, with no file of its own: a run of one chunk writes no chunk file at all.
Arrays are built from their numpy buffers and read back into numpy from theirs
(:func:`from_buffers`, :func:`string_array`, :func:`to_numpy`): pyarrow's own
conversions import pandas whenever it is installed, which a study never needs.

Chunk files are not fsync'ed: they only serve ``--resume``, which reads every one back
and recomputes any that is unreadable or holds the wrong points, so a chunk lost in an
operating-system crash costs its time, never a wrong row.  The manifest, the results
table and the manifest that marks the run complete are fsync'ed; the manifest of a run
that has begun and the summary are not (lost, they are written again by ``--resume``).
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from symflight.errors import StudyError

__all__ = [
    "Store",
    "atomic_write",
    "arrow",
    "lock_folder",
    "cannot_write",
    "release_inherited_locks",
    "LOCK",
    "from_buffers",
    "string_array",
    "to_numpy",
    "text_codes",
]


def arrow() -> Any:
    """pyarrow (with ``pyarrow.ipc`` and ``pyarrow.parquet``; ``pyarrow.csv`` is imported
    where a CSV table is written or read), with a clear message when the study extra is not
    installed."""
    try:
        import pyarrow
        import pyarrow.ipc  # noqa: F401
        import pyarrow.parquet  # noqa: F401
    except ImportError:  # pragma: no cover - depends on the environment
        raise StudyError(
            "symflight study", "", "needs pyarrow: pip install 'symflight[study]'"
        ) from None
    return pyarrow


@contextlib.contextmanager
def atomic_write(path: Path, mode: str = "wb", *, sync: bool = True) -> Iterator[Any]:
    """Write ``path`` through a temporary file, fsync (unless not ``sync``) and
    ``os.replace``: under its final name the file is always whole."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, mode) as stream:
            yield stream
            if sync:
                stream.flush()
                os.fsync(stream.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    if sync:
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


def parquet_writer(stream: Any, schema: Any) -> Any:
    """A Parquet writer of the results table: dictionary encoding only for the text columns
    (status, method, reason, case names).  Tried on the float columns, as by default, it
    is abandoned for almost all of them and costs about two thirds of the writing time
    (43 -> 14 ms per 10 000 rows of the A310 study); the values written are the same."""
    pa = arrow()
    text = [f.name for f in schema if f.type == pa.string()]
    return pa.parquet.ParquetWriter(stream, schema, use_dictionary=text)


def _kind(name: str, unit: str) -> str:
    if name in ("point", "sample", "warnings", "warnings.kinds"):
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


def _bits(flags: np.ndarray) -> Any:
    """A bit-packed Arrow buffer (least significant bit first) of the booleans ``flags``."""
    return arrow().py_buffer(np.packbits(flags, bitorder="little"))


def from_buffers(typ: Any, values: np.ndarray, valid: np.ndarray | None = None) -> Any:
    """The Arrow array of type ``typ`` (a fixed-width number or ``bool_``) holding the
    numpy array ``values`` (of the matching dtype; booleans are bit-packed), null where
    ``valid`` is False; its data buffer is ``values``' own memory, not a copy.

    Unlike ``pyarrow.array``, this never imports pandas.
    """
    pa = arrow()
    n = len(values)
    if values.dtype == bool:
        data = _bits(values)
    else:
        data = pa.py_buffer(np.ascontiguousarray(values))
    nulls = 0 if valid is None else n - int(np.count_nonzero(valid))
    mask = _bits(valid) if nulls else None
    return pa.Array.from_buffers(typ, n, [mask, data], null_count=nulls)


def string_array(values: np.ndarray) -> Any:
    """The Arrow ``string`` array of the Python strings ``values`` (None: null), built from
    its offsets and UTF-8 bytes (as :func:`from_buffers`: pandas is never imported).

    A column of few distinct texts (status, method, reason) is built from their codes:
    each distinct text is encoded once, the rows' bytes gathered with numpy."""
    pa = arrow()
    items = values.tolist()
    try:
        distinct = dict.fromkeys(items)
    except TypeError:  # (an unhashable item: shown as its str())
        return _string_array_each(items)
    if len(distinct) > _FEW_TEXTS or not all(s is None or type(s) is str for s in distinct):
        return _string_array_each(items)
    code = {s: i for i, s in enumerate(distinct)}
    codes = np.fromiter(map(code.__getitem__, items), dtype=np.int64, count=len(items))
    encoded = [b"" if s is None else s.encode("utf-8") for s in distinct]
    sizes = np.array([len(e) for e in encoded], dtype=np.int64)
    valid = np.array([s is not None for s in distinct], dtype=bool)[codes]
    lengths = sizes[codes]
    offsets = np.zeros(len(items) + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    if offsets[-1] >= 2**31:  # pragma: no cover - a chunk holds far less text
        return _string_array_each(items)
    width = int(sizes.max(initial=0))
    table = np.zeros((len(encoded), max(width, 1)), dtype=np.uint8)
    for i, e in enumerate(encoded):
        table[i, : len(e)] = np.frombuffer(e, dtype=np.uint8)
    rows = table[codes]
    data = rows[np.arange(rows.shape[1])[None, :] < lengths[:, None]]  # (row-major: in order)
    nulls = len(items) - int(np.count_nonzero(valid))
    buffers = [
        _bits(valid) if nulls else None,
        pa.py_buffer(offsets.astype(np.int32)),
        pa.py_buffer(data.tobytes()),
    ]
    return pa.Array.from_buffers(pa.string(), len(items), buffers, null_count=nulls)


#: at most this many distinct texts: :func:`string_array` builds the column from codes
_FEW_TEXTS = 256


def _string_array_each(items: list[Any]) -> Any:
    """:func:`string_array` text by text (many distinct texts, or not all strings)."""
    pa = arrow()
    items = [s if s is None or isinstance(s, str) else str(s) for s in items]
    valid = np.array([s is not None for s in items], dtype=bool)
    texts = [s or "" for s in items]
    joined = "".join(texts)
    data = joined.encode("utf-8")
    if len(data) == len(joined):  # ASCII: one byte a character
        lengths = np.fromiter(map(len, texts), dtype=np.int64, count=len(texts))
    else:
        encoded = [s.encode("utf-8") for s in texts]
        lengths = np.fromiter(map(len, encoded), dtype=np.int64, count=len(texts))
    offsets = np.zeros(len(texts) + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    if offsets[-1] >= 2**31:  # pragma: no cover - a chunk holds far less text
        return pa.array(texts, type=pa.large_string(), mask=~valid).cast(pa.string())
    nulls = len(texts) - int(np.count_nonzero(valid))
    buffers = [
        _bits(valid) if nulls else None,
        pa.py_buffer(offsets.astype(np.int32)),
        pa.py_buffer(data),
    ]
    return pa.Array.from_buffers(pa.string(), len(texts), buffers, null_count=nulls)


_NUMPY = {"double": np.float64, "int64": np.int64, "int8": np.int8, "int32": np.int32}


def to_numpy(column: Any) -> np.ndarray:
    """The numpy array of an Arrow (chunked) array, decoded from its buffers, as
    ``to_numpy(zero_copy_only=False)`` gives it (nulls: NaN in numbers, which makes an
    integer column float; None in booleans and strings, which are object arrays) — but
    without importing pandas, as ``to_numpy`` does whenever it is installed.

    Raises
    ------
    TypeError
        For a type a study's table does not hold.
    """
    chunks = list(getattr(column, "chunks", [column]))
    parts = [_chunk_to_numpy(c) for c in chunks]
    if not parts:
        return np.empty(0, dtype=_NUMPY.get(str(column.type), object))
    return parts[0] if len(parts) == 1 else np.concatenate(parts)


def _chunk_to_numpy(a: Any) -> np.ndarray:
    n, off, typ = len(a), a.offset, str(a.type)
    bufs = a.buffers()
    valid = None
    if a.null_count:
        valid = _unbits(bufs[0], off, n)
    if typ in _NUMPY:
        dtype = np.dtype(_NUMPY[typ])
        values = np.frombuffer(bufs[1], dtype=dtype, count=n, offset=off * dtype.itemsize)
        if valid is None:
            return values.copy()
        return np.where(valid, values, np.nan)
    if typ == "bool":
        out: np.ndarray = _unbits(bufs[1], off, n)
    elif typ == "string":
        ends = np.frombuffer(bufs[1], dtype=np.int32, count=n + 1, offset=4 * off)
        data = np.frombuffer(bufs[2], dtype=np.uint8) if bufs[2] is not None else np.empty(0, "u1")
        out = _strings(ends.astype(np.int64), data)
    else:
        raise TypeError(f"no numpy conversion of an Arrow {typ} column")
    if valid is not None:
        out = out.astype(object)
        out[~valid] = None
    return out


def _strings(ends: np.ndarray, data: np.ndarray) -> np.ndarray:
    """The Python strings between the offsets ``ends`` into the UTF-8 bytes ``data`` (an
    object array).  (One string at a time: as fast here as a fixed-width numpy block.)"""
    raw = data.tobytes()
    bounds = ends.tolist()
    out = np.empty(len(bounds) - 1, dtype=object)
    out[:] = [raw[bounds[i] : bounds[i + 1]].decode("utf-8") for i in range(len(out))]
    return out


def text_codes(column: Any, rows: np.ndarray | None = None) -> tuple[np.ndarray, list[str | None]]:
    """The text column ``column`` (an Arrow string (chunked) array) at ``rows`` (default:
    all) as codes into its distinct texts: ``(codes, texts)`` with ``texts[codes[i]]`` the
    text of row ``rows[i]`` (None: null), ``texts`` in the order of their first row.

    Only the distinct texts are decoded: the rows are compared as bytes (a text column of
    a study has few distinct values), which is what the summary needs of ``status``,
    ``method`` and ``reason`` instead of a Python string per row.
    """
    chunks = list(getattr(column, "chunks", [column]))
    sizes = [len(c) for c in chunks]
    bounds = np.concatenate([[0], np.cumsum(sizes, dtype=np.int64)])
    picked = np.arange(bounds[-1]) if rows is None else np.asarray(rows, dtype=np.int64)
    codes = np.empty(len(picked), dtype=np.int64)
    found: dict[str | None, int] = {}
    for c, a in enumerate(chunks):
        at = (picked >= bounds[c]) & (picked < bounds[c + 1])
        if not at.any():
            continue
        local, texts = _chunk_codes(a, picked[at] - bounds[c])
        remap = np.array([found.setdefault(x, len(found)) for x in texts], dtype=np.int64)
        codes[at] = remap[local]
    texts = list(found)
    if len(chunks) > 1 and len(texts) > 1:  # in the order of their first row in ``rows``
        first = np.full(len(texts), len(codes), dtype=np.int64)
        np.minimum.at(first, codes, np.arange(len(codes)))
        order = np.argsort(first, kind="stable")
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        codes, texts = rank[codes], [texts[i] for i in order]
    return codes, texts


def _chunk_codes(a: Any, rows: np.ndarray) -> tuple[np.ndarray, list[str | None]]:
    """:func:`text_codes` of one Arrow string array (``rows``: indices into it)."""
    n, off = len(a), a.offset
    bufs = a.buffers()
    ends = np.frombuffer(bufs[1], dtype=np.int32, count=n + 1, offset=4 * off).astype(np.int64)
    data = np.frombuffer(bufs[2], dtype=np.uint8) if bufs[2] is not None else np.empty(0, "u1")
    starts, lengths = ends[rows], ends[rows + 1] - ends[rows]
    if a.null_count:  # a null is its own value: length -1
        lengths = np.where(_unbits(bufs[0], off, n)[rows], lengths, -1)
    width = max(int(lengths.max(initial=0)), 0)
    # each row as one fixed-width record: its length (4 bytes; not needed, without nulls
    # and NUL bytes, for the zero padding to tell texts apart), then its bytes, zero-padded
    head = 4 if a.null_count or not data.all() else 0
    size = max(head + width, 1)
    if size <= 8:  # (a whole record in one 8-byte integer: sorted as numbers)
        size = 8
    keys = np.zeros((len(rows), size), dtype=np.uint8)
    if head:
        keys[:, :4] = lengths.astype("<i4").view(np.uint8).reshape(-1, 4)
    inside = np.arange(width)[None, :] < lengths[:, None]
    keys[:, head : head + width][inside] = data[
        (starts[:, None] + np.arange(width)[None, :])[inside]
    ]
    records = keys.view(np.uint64 if size == 8 else f"V{size}").ravel()
    _, first, inverse = np.unique(records, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")  # distinct texts in the order of their first row
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    texts: list[str | None] = []
    for i in first[order].tolist():
        length = int(lengths[i])
        texts.append(None if length < 0 else keys[i, head : head + length].tobytes().decode())
    return rank[inverse.ravel()], texts


def _unbits(buf: Any, offset: int, n: int) -> np.ndarray:
    """The booleans of ``n`` bits from bit ``offset`` of a bit-packed Arrow buffer."""
    bits = np.unpackbits(np.frombuffer(buf, dtype=np.uint8), bitorder="little")
    return bits[offset : offset + n].astype(bool)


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

    def write_manifest(self, *, sync: bool = True, **extra: Any) -> None:
        """Write the manifest (``sync``: to disk, as the one that marks the run complete)."""
        self.out.mkdir(parents=True, exist_ok=True)
        doc = {**self.meta, "columns": self.units, **extra}
        with atomic_write(self.out / self.MANIFEST, "w", sync=sync) as stream:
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
        """The Arrow table of a chunk's columns (NaN and unassessed Levels as null).

        Every column is built from its buffers (:func:`from_buffers`): ``pyarrow.array``
        on a numpy array or a list imports pandas whenever it is installed (about 0.25 s
        of a 10 000-point study), which a study never needs.
        """
        pa = arrow()
        case = cols.get("case")
        schema = self.schema("str" if case is not None and case.dtype == object else None)
        failed = np.asarray(cols["status"] != "ok", dtype=bool)
        arrays = []
        for f in schema:
            v = cols[f.name]
            kind = _kind(f.name, self.units[f.name])
            if f.type == pa.string():
                arrays.append(string_array(v))
            elif kind == "float":
                v = np.asarray(v, dtype=np.float64)
                arrays.append(from_buffers(f.type, v, np.isfinite(v)))
            elif kind == "level":
                v = np.asarray(v)
                arrays.append(from_buffers(f.type, v.astype(np.int8), v != 0))
            elif kind == "bool":
                arrays.append(from_buffers(f.type, np.asarray(v, dtype=bool), ~failed))
            else:
                arrays.append(from_buffers(f.type, np.asarray(v, dtype=np.int64)))
        return pa.Table.from_arrays(arrays, schema=schema)

    def write_chunk(self, k: int, cols: dict[str, np.ndarray]) -> Any:
        """Write chunk ``k``'s file; returns its Arrow table."""
        pa = arrow()
        self.chunks.mkdir(parents=True, exist_ok=True)
        table = self.table(cols)
        with atomic_write(self.chunk_path(k), sync=False) as stream:
            with pa.ipc.new_file(stream, table.schema) as writer:
                writer.write_table(table)
        return table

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
                points = to_numpy(table.column("point"))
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
        """Stream the chunk files, in order, into the results table(s); feed ``consumers``."""
        results = Results(self, plan, table, consumers, set(range(plan.n_chunks)))
        try:
            return results.close()
        finally:
            results.abort()

    def iter_results(self, table: str, columns: list[str]) -> Iterator[Any]:
        """Batches of the finished results table (for a study that is already complete)."""
        pa = arrow()
        path = self.result_paths(table)[0]
        if path.suffix == ".parquet":
            pf = pa.parquet.ParquetFile(path)
            for batch in pf.iter_batches(columns=columns):
                yield pa.Table.from_batches([batch])
        else:
            import pyarrow.csv as pcsv

            opts = pcsv.ConvertOptions(include_columns=columns)
            reader = pcsv.open_csv(path, convert_options=opts)
            for batch in reader:
                yield pa.Table.from_batches([batch])


class Results:
    """The results table(s) of a run, written in chunk order as the chunks finish.

    :meth:`add` takes a finished chunk (its table, whose file is written); a chunk that
    comes before its turn is left in its file and read back when its turn comes, so
    memory holds one chunk.  Each table goes to ``consumers`` (the summary, the plots'
    data) in the same order.  The files are written under temporary names; :meth:`close`
    syncs them and moves them into place once every chunk is in, :meth:`abort` removes
    them (the chunk files stay, for ``--resume``).
    """

    def __init__(
        self, store: Store, plan: Any, table: str, consumers: list[Any], done: set[int]
    ) -> None:
        self.store, self.n = store, plan.n_chunks
        self.paths = store.result_paths(table)
        self.consumers = consumers
        self.next = 0
        self.waiting = set(done)  # chunk files not yet written to the table
        self.schema: Any = None
        self.writers: list[Any] = []
        self.streams: list[Any] = []
        self.tmps: list[tuple[Path, Path]] = []
        self._drain()

    def completes(self, k: int) -> bool:
        """Whether chunk ``k``, written now, completes the table: every other chunk is in it
        or waits in its file.  Such a chunk needs no file of its own (it serves only
        ``--resume``, and the run ends as it goes in; a run stopped now recomputes it)."""
        return k == self.next and self.waiting == set(range(k + 1, self.n))

    def add(self, k: int, table: Any) -> None:
        """Chunk ``k`` is finished: ``table`` is its Arrow table, also in its file."""
        if k != self.next:
            self.waiting.add(k)
            return
        self._write(table)
        self._drain()

    def _drain(self) -> None:
        while self.next in self.waiting:
            self.waiting.discard(self.next)
            self._write(self.store.read_chunk(self.next))

    def _open(self, schema: Any) -> None:
        arrow()  # (pyarrow present, or one line saying so)
        self.schema = schema
        for path in self.paths:
            tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
            stream = open(tmp, "wb")  # noqa: SIM115 - closed in close() or abort()
            self.streams.append(stream)
            self.tmps.append((tmp, path))
            if path.suffix == ".parquet":
                self.writers.append(parquet_writer(stream, schema))
            else:
                import pyarrow.csv as pcsv

                opts = pcsv.WriteOptions(quoting_style="needed", quoting_header="none")
                self.writers.append(pcsv.CSVWriter(stream, schema, write_options=opts))

    def _write(self, t: Any) -> None:
        if self.schema is None:
            self._open(t.schema)
        elif not t.schema.equals(self.schema):
            t = t.cast(self.schema)
        for w in self.writers:
            w.write_table(t)
        for c in self.consumers:
            c(t)
        self.next += 1

    def close(self, *, sync_folder: bool = True) -> list[Path]:
        """Finish the table(s) (every chunk must be in), sync them to disk and move them
        into place; then sync the folder (unless not ``sync_folder``: the caller syncs it
        next, e.g. by writing the manifest, which covers the table's renaming too)."""
        self._drain()
        if self.next != self.n:  # pragma: no cover - the runner only closes complete runs
            raise RuntimeError(f"results: {self.n - self.next} chunks missing")
        for w in self.writers:
            w.close()
        for stream in self.streams:
            stream.flush()
            os.fsync(stream.fileno())
            stream.close()
        for tmp, path in self.tmps:
            os.replace(tmp, path)
        self.tmps = []
        if sync_folder:
            _sync_dir(self.store.out)
        return self.paths

    def abort(self) -> None:
        """Remove the unfinished table(s) (nothing if :meth:`close` moved them into place)."""
        if self.tmps:
            for w in self.writers:  # (closed now: a writer closed later writes to a closed file)
                with contextlib.suppress(Exception):
                    w.close()
        for stream in self.streams:
            if not stream.closed:
                stream.close()
        for tmp, _ in self.tmps:
            with contextlib.suppress(OSError):
                tmp.unlink()
        self.tmps = []
