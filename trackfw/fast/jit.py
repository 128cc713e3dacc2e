"""numba, when it is there: the ``njit`` decorator of the compiled kernels and its cache.

The kernels of :mod:`trackfw.fast` are plain Python functions of scalars and arrays,
decorated with :func:`njit`. With numba installed they compile on first use
(``cache=True``: the machine code is kept on disk and loaded in a fraction of a second
by the next process); without numba, or with ``NUMBA_DISABLE_JIT=1``, :func:`njit`
leaves them as Python functions, :func:`available` is false and the tracker runs its
numpy path instead (the kernels still run, slowly, which the oracle tests use).

The on-disk cache: ``$NUMBA_CACHE_DIR`` if you set it; else ``numba-<stamp>`` in
``__pycache__`` beside this package when that is writable, or in
``$XDG_CACHE_HOME/trackfw`` (default ``~/.cache/trackfw``) for an installed, read-only
package. ``<stamp>`` hashes the sources of this package: numba invalidates a cached
function when its own file changes but not when a kernel it calls from another file
does, so an edit of any kernel starts a fresh cache (and ``TRACKFW_NUMBA_INTERNALS=0``,
below, one of its own). (Without ``NUMBA_CACHE_DIR`` of your own, trackfw sets it for
the process, so other numba code of the process caches there too.)

Processes that start at once on a cold cache (a multirun's jobs, a test suite's workers
and the command-line runs of its tests) compile the driver once, not once each:
:func:`compile_lock` holds an exclusive lock on ``.trackfw-compile.lock`` in the cache
directory (``.trackfw-compile-reference.lock`` for the reference combination's drivers)
over a process's first compiled call, so the others wait for it and then load the
machine code it wrote (numba's cache has no lock of its own). Where ``fcntl`` is
missing (Windows) or the file cannot be opened, there is no lock (each compiles).

Three speed-ups use numba internals: :func:`view`'s intrinsic (one array header over the
workspace, where ``reshape`` calls a C helper per array), ``njit(refcounts=False)``
(numba's private ``_nrt`` option) and :func:`entry_point` (a compiled overload called
without numba's dispatch). ``TRACKFW_NUMBA_INTERNALS=0`` turns them off, for a numba
release that changed them: the same results, a little slower.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, TypeVar

F = TypeVar("F", bound=Callable[..., Any])

_HERE = Path(__file__).resolve().parent


def _writable(directory: Path) -> bool:
    """Whether files can be created in ``directory`` (created if missing)."""
    try:
        directory.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=directory, prefix=".probe"):
            pass
    except OSError:
        return False
    return True


_USER_CACHE = os.environ.get("NUMBA_CACHE_DIR")


def _source_stamp() -> str:
    """A hash of this package's sources (the kernels and what they call)."""
    h = hashlib.sha1()
    for path in sorted(_HERE.glob("*.py")):
        h.update(path.read_bytes())
    return h.hexdigest()[:12]


def cache_dir() -> Path:
    """Where the compiled kernels are cached (see the module docstring)."""
    if _USER_CACHE:
        return Path(_USER_CACHE)
    stamp = f"numba-{_source_stamp()}"
    if os.environ.get("TRACKFW_NUMBA_INTERNALS", "1") == "0":   # compiled otherwise
        stamp += "-public"
    if _writable(_HERE / "__pycache__"):
        return _HERE / "__pycache__" / stamp
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "trackfw" / stamp


def _setup_cache() -> None:
    """Point numba at a writable cache directory before it compiles anything."""
    if _USER_CACHE:
        return
    target = cache_dir()
    if _writable(target):
        os.environ["NUMBA_CACHE_DIR"] = str(target)
    else:   # nowhere to write: a per-process temporary directory (compiles every run)
        os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="trackfw-numba-")


_numba: Any = None     # the numba module and its configuration, when installed
_config: Any = None
try:
    _setup_cache()
    import numba as _numba_module
    from numba.core import config as _numba_config

    _numba, _config = _numba_module, _numba_config
    if os.environ.get("NUMBA_CACHE_DIR"):   # numba read its config at import: keep in step
        _config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]
except ImportError:   # pragma: no cover - exercised by the fallback test in a subprocess
    pass


def cached(driver: str, directory: str | Path | None = None) -> bool:
    """Whether numba's cache (``directory``, default the one in use) holds an index of
    the driver ``driver`` (``"run_frames"``, ``"run_cycle"``, ``"run_reference_cycle"``):
    False means its first call in a process compiles it (minutes, not seconds)."""
    root = Path(directory) if directory is not None else Path(
        os.environ.get("NUMBA_CACHE_DIR") or cache_dir())
    return root.is_dir() and any(root.glob(f"**/*.{driver}-*.nbi"))


def available() -> bool:
    """Whether the kernels run compiled: numba is installed and not disabled
    (``NUMBA_DISABLE_JIT=1``)."""
    if _numba is None:
        return False
    return not bool(_config.DISABLE_JIT)


@contextmanager
def compile_lock(family: str = "general") -> Iterator[None]:
    """An exclusive lock, across processes, on a lock file of the numba cache directory
    while the body runs (a process's first call of a compiled driver): another process
    compiling the same family of drivers into the same cache finishes first, and this
    one's call then loads what it wrote. ``family``: ``"general"`` (``run_cycle``,
    ``run_frames``: ``.trackfw-compile.lock``) or ``"reference"`` (the reference
    combination's ``run_reference_cycle``, ``run_reference_frames``:
    ``.trackfw-compile-reference.lock``), so that a process that needs only the
    reference drivers (about a minute to compile) does not wait for another's
    ``run_cycle`` (some four). No lock without numba, with ``NUMBA_DISABLE_JIT``,
    without ``fcntl`` or when the file cannot be opened; inside the lock of the same
    family (the same thread) it is held already."""
    held = _held()
    if not available() or family in held:   # or this thread holds it
        yield
        return
    try:
        import fcntl
    except ImportError:     # pragma: no cover - Windows
        yield
        return
    directory = Path(os.environ.get("NUMBA_CACHE_DIR") or cache_dir())
    name = ".trackfw-compile.lock" if family == "general" else f".trackfw-compile-{family}.lock"
    try:
        directory.mkdir(parents=True, exist_ok=True)
        handle = open(directory / name, "a")  # noqa: SIM115
    except OSError:
        yield
        return
    with handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        held.add(family)
        try:
            yield
        finally:
            held.discard(family)
            fcntl.flock(handle, fcntl.LOCK_UN)


def _held() -> set[str]:
    """The lock families this thread holds (a nested use of one does not lock again: a
    second lock of the same file by the same process would wait for itself)."""
    held: set[str] | None = getattr(_LOCKS_HELD, "families", None)
    if held is None:
        held = _LOCKS_HELD.families = set()
    return held


_LOCKS_HELD = threading.local()


def njit(fn: F | None = None, *, inline: str = "never", refcounts: bool = True) -> Any:
    """``numba.njit(cache=True)`` when numba is installed, else the function itself.

    ``inline="always"`` inlines the function into its callers at numba's level, so that
    constant arguments (matrix sizes) reach its loops and the compiler unrolls them.

    ``refcounts=False`` compiles the function without numba's reference counting (its
    ``_nrt`` flag), for kernels that only read and write the arrays they are given (no
    allocation, no array returned or kept): numba increfs a function's array arguments
    on entry and decrefs each where it dies, which its pruning often leaves in place, two
    atomic operations per array per call (a 4 x 4 Joseph update: about a fifth of its
    time); the caller holds the arrays alive anyway."""
    def wrap(f: F) -> F:
        if _numba is None:
            return f
        options: dict[str, Any] = {} if refcounts or not _NRT_OPTION else {"_nrt": False}
        return _numba.njit(cache=True, nogil=True, inline=inline,
                           **options)(f)  # type: ignore[no-any-return]
    return wrap if fn is None else wrap(fn)


def _has_nrt_option() -> bool:
    """Whether this numba takes the (private) ``_nrt`` target option: a numba without it
    compiles every kernel with reference counting (correct, a little slower)."""
    try:
        from numba.core.cpu import CPUTargetOptions
    except ImportError:     # pragma: no cover - a numba whose internals moved
        return False
    return hasattr(CPUTargetOptions, "_nrt")


#: ``TRACKFW_NUMBA_INTERNALS=0`` turns off the uses of numba internals (``view``'s
#: intrinsic, ``_nrt`` and :func:`entry_point`): the kernels compile with numba's public
#: API only (a numba release that changed them; the same results, a little slower)
_INTERNALS = os.environ.get("TRACKFW_NUMBA_INTERNALS", "1") != "0"
_NRT_OPTION = _INTERNALS and _numba is not None and _has_nrt_option()


def view(ws: Any, o: int, shape: tuple[int, ...]) -> Any:
    """The C-contiguous array of ``shape`` over ``ws[o:]`` (1-d, contiguous; the caller
    checks that it fits): ``ws[o:o + size].reshape(shape)``. Compiled, it is one array
    header over the workspace's memory (an intrinsic below): numba's ``reshape`` calls a
    C helper for every array, which the compiled cycle felt, carving some 70 per frame."""
    size = 1
    for k in shape:
        size *= k
    return ws[o:o + size].reshape(shape)


try:    # numba internals: a numba that moved them compiles view's reshape instead
    if _numba is None or not _INTERNALS:
        raise ImportError("no numba, or its internals not to be used")
    from numba.core import cgutils, types
    from numba.core.imputils import impl_ret_borrowed
    from numba.extending import intrinsic, overload
    from numba.np.arrayobj import make_array, populate_array
    _INTRINSIC_VIEW = True
except ImportError:
    _INTRINSIC_VIEW = False

if _INTRINSIC_VIEW:
    @intrinsic
    def _view(typingctx: Any, ws: Any, o: Any, shape: Any) -> Any:
        """``view``'s array: ``ws``'s data from element ``o``, ``shape``'s C strides, the
        workspace's meminfo (a borrowed view: the workspace stays alive)."""
        ndim = len(shape)
        array_type = types.Array(ws.dtype, ndim, "C")

        def codegen(context: Any, builder: Any, sig: Any, args: Any) -> Any:
            src = make_array(sig.args[0])(context, builder, value=args[0])
            dims = [context.cast(builder, d, t, types.intp)
                    for d, t in zip(cgutils.unpack_tuple(builder, args[2]), sig.args[2],
                                    strict=True)]
            itemsize = context.get_constant(
                types.intp, context.get_abi_sizeof(context.get_data_type(sig.args[0].dtype)))
            strides = [itemsize] * ndim
            for k in range(ndim - 2, -1, -1):
                strides[k] = builder.mul(strides[k + 1], dims[k + 1])
            start = context.cast(builder, args[1], sig.args[1], types.intp)
            out = make_array(array_type)(context, builder)
            populate_array(out, data=cgutils.gep_inbounds(builder, src.data, start),
                           shape=dims, strides=strides, itemsize=itemsize, meminfo=src.meminfo)
            return impl_ret_borrowed(context, builder, array_type, out._getvalue())

        return array_type(ws, o, shape), codegen

    @overload(view, inline="always")
    def _view_overload(ws: Any, o: Any, shape: Any) -> Any:
        def impl(ws: Any, o: Any, shape: Any) -> Any:   # pragma: no cover - compiled
            return _view(ws, o, shape)  # type: ignore[call-arg]
        return impl
elif _numba is not None:
    view = njit(view, inline="always")  # type: ignore[assignment]


def entry_point(driver: Any, args: tuple[Any, ...]) -> Any:
    """The Python entry point of the machine code ``driver`` compiled for the types of
    ``args`` (what numba's dispatcher calls once it has typed every argument and looked
    up the overload), or None: numba absent or disabled (``driver`` a plain function),
    ``TRACKFW_NUMBA_INTERNALS=0``, no such overload, or a dispatcher that is not as this
    expects. Valid only for arguments of those same types: numba's unboxing checks an
    array's item size, not its number of dimensions or its order, and converts a number
    to the parameter's type (a float given to an int64 parameter is truncated)."""
    if _numba is None or not _INTERNALS:
        return None
    try:
        sig = tuple(_numba.typeof(a) for a in args)
        return driver.overloads[sig].entry_point
    except Exception:   # a plain function (NUMBA_DISABLE_JIT), or other internals
        return None
