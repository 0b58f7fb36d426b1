"""CasADi Functions compiled to native code, cached on disk, and evaluated for n points at once.

A study evaluates the same few Functions (trim step, parametric parts, A/B) for
every point.  CasADi's virtual machine interprets them; the C code that
``casadi.CodeGenerator`` writes for them, compiled once with the system's C
compiler and loaded with ``casadi.external``, gives the same numbers (bit for bit,
on this machine: the same operations in the same order) about three times faster.

The shared library is cached under ``$SYMFLIGHT_CACHE_DIR`` (default
``$XDG_CACHE_HOME/symflight`` or ``~/.cache/symflight``), in ``native/``, named by a
hash of the serialised Function, the CasADi version, the compiler and its flags, so
a changed model never loads a stale library.  It is written to a temporary name and
renamed into place, so parallel workers can compile the same Function at once.

``SYMFLIGHT_NATIVE=off`` turns this off; without a C compiler (``$CC``, else ``cc``)
or when compiling fails, the virtual machine is used, with the same results.  The C is
compiled without fused multiply-adds (``-ffp-contract=off``), which would change the
rounding.

:class:`Mapped` evaluates a Function (compiled or not) for ``n`` points in one call,
through zero-copy buffers on numpy arrays: the studies' trim and A/B
(:mod:`symflight.study.batch`) and the sensitivities (:mod:`symflight.analysis.sensitivity_cache`).
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import platform
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from symflight.errors import UsageError

__all__ = [
    "Mapped",
    "native",
    "native_all",
    "cache_dir",
    "cache_root",
    "compiler",
    "enabled",
    "write_atomic",
    "FLAGS",
]

#: how the generated C is compiled; no fused multiply-add (``-ffp-contract=off``), so the
#: compiled code rounds exactly as CasADi's virtual machine does
FLAGS: tuple[str, ...] = ("-O2", "-ffp-contract=off", "-fPIC", "-shared")

_FAILED: set[str] = set()  # keys that did not compile in this process (not retried)


_ON = ("auto", "on", "1", "yes", "true")
_OFF = ("off", "0", "no", "false")


def enabled() -> bool:
    """Whether ``SYMFLIGHT_NATIVE`` allows native code: ``auto`` (default), ``on``, ``1``,
    ``yes``, ``true`` do; ``off``, ``0``, ``no``, ``false`` do not.

    Raises
    ------
    UsageError
        For any other value (a typo never silently means "on").
    """
    value = os.environ.get("SYMFLIGHT_NATIVE", "auto")
    word = value.strip().lower()
    if word in _ON:
        return True
    if word in _OFF:
        return False
    raise UsageError(
        f"SYMFLIGHT_NATIVE={value}", f"expected one of {', '.join(_ON + _OFF)}, found {value!r}"
    )


def compiler() -> list[str] | None:
    """The C compiler command: ``$CC`` (split like a shell, e.g. ``ccache gcc``), else
    ``cc`` (or ``gcc``) on the PATH; None if there is none."""
    cc = os.environ.get("CC")
    if cc:
        import shlex

        words = shlex.split(cc)
        exe = _which(words[0]) if words else None
        return [exe, *words[1:]] if exe else None
    exe = _which("cc") or _which("gcc")
    return [exe] if exe else None


def _which(name: str) -> str | None:
    """``shutil.which(name)`` (an executable file, by path or on the PATH), without
    importing shutil at start-up."""
    if os.sep in name:
        return name if os.path.isfile(name) and os.access(name, os.X_OK) else None
    for folder in os.environ.get("PATH", os.defpath).split(os.pathsep):
        path = os.path.join(folder or os.curdir, name)
        if os.path.isfile(path) and os.access(path, os.X_OK):
            return path
    return None


def _compiler_id(cc: Sequence[str]) -> str:
    """Which compiler ``cc`` is, without running it: for each of its words that names an
    executable, the file it resolves to (through symbolic links), its size and its time of
    modification — a compiler installed, upgraded or switched changes them.  (Running
    ``cc --version`` cost every study process a few milliseconds up to tens of them on a
    loaded machine.)"""
    parts = []
    for word in cc:
        exe = _which(word) if not word.startswith("-") else None
        if exe is None:
            parts.append(word)
            continue
        real = os.path.realpath(exe)
        try:
            st = os.stat(real)
        except OSError:
            parts.append(real)
            continue
        parts.append(f"{real}:{st.st_size}:{st.st_mtime_ns}")
    return " ".join(parts)


def cache_root() -> Path:
    """The symflight cache: ``$SYMFLIGHT_CACHE_DIR``, else ``$XDG_CACHE_HOME/symflight``, else
    ``~/.cache/symflight``."""
    root = os.environ.get("SYMFLIGHT_CACHE_DIR")
    if root:
        return Path(root)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "symflight"


def cache_dir() -> Path:
    """Where compiled Functions are kept (``native/`` inside :func:`cache_root`); the
    serialised symbolic Functions of :mod:`symflight.analysis.sensitivity` are kept there too."""
    return cache_root() / "native"


def write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file renamed into place (other
    processes see the whole file or none); the folder is created if need be.

    Raises
    ------
    OSError
        If the folder or the file cannot be written.
    """
    import tempfile  # (only when a file is written: not on a study's start-up path)

    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _key(fns: Sequence[ca.Function], cc: list[str]) -> str:
    """The library's name: the Functions, CasADi, the compiler (which file it is,
    :func:`_compiler_id`), the flags and the platform (machine architecture too: a shared
    home holds several)."""
    h = hashlib.sha256()
    parts = [fn.serialize() for fn in fns]
    for part in (
        *parts,
        ca.__version__,
        _compiler_id(cc),
        " ".join(FLAGS),
        sys.platform,
        platform.machine(),
    ):
        h.update(part.encode())
        h.update(b"\0")
    return f"{'+'.join(fn.name() for fn in fns)}-{h.hexdigest()[:24]}"


def native(fn: ca.Function, *, compile_missing: bool = True) -> ca.Function | None:
    """``fn`` as compiled native code, or None where that is not available.

    Parameters
    ----------
    fn : casadi.Function
        An SX Function (its inputs and outputs keep their shapes).
    compile_missing : bool
        Compile it if it is not in the cache yet (else only a cached library is used).

    Returns
    -------
    casadi.Function or None
        The external Function, evaluating to the same numbers as ``fn``; None when
        native code is turned off, there is no compiler, compiling failed, or it is
        not cached and ``compile_missing`` is False.
    """
    found = native_all([fn], compile_missing=compile_missing)
    return found[0] if found is not None else None


#: :func:`native` by another name (``Mapped``'s argument ``native`` hides it there)
to_native = native


def native_all(
    fns: Sequence[ca.Function], *, compile_missing: bool = True
) -> list[ca.Function] | None:
    """Several Functions (distinct names) in one library: one compiler run for all.

    As :func:`native`, for all of ``fns`` or (None) for none of them.
    """
    names = [fn.name() for fn in fns]
    if not enabled() or not fns or len(set(names)) != len(names):
        return None
    cc = compiler()
    if cc is None:
        return None
    key = _key(fns, cc)
    folder = cache_dir()
    lib = folder / f"{key}.so"
    if not lib.exists():
        if not compile_missing or key in _FAILED:
            return None
        import subprocess  # (only a compiling process needs it)

        try:
            _compile(fns, cc, folder, lib)
        except (OSError, subprocess.SubprocessError):
            _FAILED.add(key)
            return None
    try:
        return [ca.external(name, str(lib)) for name in names]
    except RuntimeError:  # a damaged library: build it again next time
        _FAILED.add(key)
        with contextlib.suppress(OSError):  # (a read-only cache keeps it; the VM runs)
            lib.unlink()
        return None


#: build folders older than this (seconds) were left by a killed build: removed
_STALE = 3600.0


def _compile(fns: Sequence[ca.Function], cc: list[str], folder: Path, lib: Path) -> None:
    import shutil
    import subprocess
    import tempfile

    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.glob(".build-*"):
        with contextlib.suppress(OSError):
            if time.time() - old.stat().st_mtime > _STALE:
                shutil.rmtree(old)
    work = Path(tempfile.mkdtemp(prefix=".build-", dir=folder))
    try:
        source = "functions.c"
        gen = ca.CodeGenerator(source, {"with_header": False})
        for fn in fns:
            gen.add(fn)
        gen.generate(f"{work}{os.sep}")
        tmp = work / lib.name
        subprocess.run(
            [*cc, *FLAGS, str(work / source), "-o", str(tmp), "-lm"],
            check=True,
            capture_output=True,
            timeout=300,
        )
        os.replace(tmp, lib)  # atomic: other processes see the whole library or none
    finally:
        shutil.rmtree(work, ignore_errors=True)


class Mapped:
    """A CasADi Function evaluated for ``n`` points in one call.

    Arguments and results are C-contiguous ``(n, nnz)`` float arrays (which is the
    column-major ``nnz × n`` layout of ``Function.map``), passed without copies
    through ``Function.buffer``.  The map has a fixed block size (creating a map
    costs time proportional to its size), so ``n`` points take ⌈n/block⌉ calls; the
    last block is padded.  Outputs must be dense.

    With ``native`` the Function runs as compiled C where that is available
    (:func:`native`; ``compile_missing``: compile it if it is
    not cached yet), else in CasADi's virtual machine — the same numbers either way.
    Pickling sends the symbolic Function; the receiving process decides again.
    Each thread evaluates through its own buffer, so threads may share a Mapped.
    """

    BLOCK = 256

    def __init__(
        self,
        fn: ca.Function,
        *,
        native: bool = False,
        compile_missing: bool = True,
        compiled: ca.Function | None = None,
    ) -> None:
        self.fn = fn
        self._options = {
            "native": native or compiled is not None,
            "compile_missing": compile_missing,
        }
        self._in = [fn.nnz_in(i) for i in range(fn.n_in())]
        self._out = [fn.nnz_out(i) for i in range(fn.n_out())]
        self._local = threading.local()  # one buffer per thread (Dask workers run threads)
        if compiled is None and native:
            compiled = to_native(fn, compile_missing=compile_missing)
        #: the Function evaluated: compiled C (``compiled``, or looked up), or ``fn`` itself
        self.run = compiled if compiled is not None else fn
        self.native = compiled is not None

    def __getstate__(self) -> dict[str, Any]:
        return {"fn": self.fn, "options": self._options}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(state["fn"], **state.get("options", {}))

    def __call__(self, *args: np.ndarray) -> list[np.ndarray]:
        n = int(args[0].shape[0])
        block = self.BLOCK
        outs = [np.empty((n, k)) for k in self._out]
        if n == 0:
            return outs
        buffer = getattr(self._local, "buffer", None)
        if buffer is None:
            buffer = self._local.buffer = self.run.map(block).buffer()
        ins = [self._checked(i, a, n) for i, a in enumerate(args)]
        full = n - n % block
        for s in range(0, full, block):
            self._trigger(buffer, [a[s : s + block] for a in ins], [o[s : s + block] for o in outs])
        if full < n:
            rest = n - full
            pad_in = [
                np.concatenate([a[full:], np.repeat(a[-1:], block - rest, axis=0)]) for a in ins
            ]
            pad_out = [np.empty((block, k)) for k in self._out]
            self._trigger(buffer, pad_in, pad_out)
            for o, po in zip(outs, pad_out, strict=True):
                o[full:] = po[:rest]
        return outs

    def _checked(self, i: int, a: np.ndarray, n: int) -> np.ndarray:
        a = np.ascontiguousarray(a, dtype=float)
        if a.shape != (n, self._in[i]):
            raise ValueError(
                f"{self.fn.name()} input {i}: expected {(n, self._in[i])}, found {a.shape}"
            )
        return a

    def _trigger(self, buffer: Any, ins: list[np.ndarray], outs: list[np.ndarray]) -> None:
        """One call of the map on one block (views into contiguous rows)."""
        buf, trigger = buffer
        for i, a in enumerate(ins):
            if self._in[i]:
                buf.set_arg(i, memoryview(a))
        for i, o in enumerate(outs):
            if self._out[i]:
                buf.set_res(i, memoryview(o))
        trigger()
