"""The run manifest: the output policy of ``trackfw-run`` (docs/reliability.md).

A run directory is complete when, and only when, its ``manifest.json`` says so and the
files agree. The manifest is written last, atomically, and lists every output with its
size and SHA-256, the SHA-256 of the run's config (the YAML the run dumped), of its
input (every file the loader reads: ``recording.yaml`` and the tables of each
recording; nothing for a simulated run, whose config is its input) and of trackfw's own
code (:func:`code_digest`: a run of the same config on changed code is a different
run). A run first
removes an earlier manifest (and the earlier ``metrics.csv``, the file other tools
look for), so a run killed at any point leaves a directory that :func:`verify` refuses:

``skip_done=true`` skips a job only if :func:`verify` accepts its directory for the
same config, the same input and the same trackfw code (an edited recording, a changed
config, an edited or updated trackfw, or a missing or altered output runs the job
again). ``trackfw-collect`` takes a directory holding
``metrics.csv`` as finished: as a run removes the earlier one first and writes it
after every other output, such a file is always the current run's.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from trackfw.atomic import write_atomic

__all__ = ["MANIFEST", "code_digest", "input_digest", "invalidate", "sha256_file",
           "sha256_text", "verify", "write_manifest"]

MANIFEST = "manifest.json"
FORMAT = "trackfw-run-manifest"
VERSION = 1
_CHUNK = 1 << 20


def sha256_file(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while chunk := f.read(_CHUNK):
            h.update(chunk)
    return h.hexdigest()


def sha256_text(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _recording_dirs(path: Path) -> list[Path]:
    if (path / "recording.yaml").exists():
        return [path]
    if not path.is_dir():
        return []
    return sorted(d for d in path.iterdir() if d.is_dir() and (d / "recording.yaml").is_file())


@functools.lru_cache(maxsize=1)
def code_digest() -> str:
    """SHA-256 over trackfw's Python sources (each file's path in the package and
    content): what a run's outputs depend on besides its config and input."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for f in sorted(root.rglob("*.py")):
        h.update(f"{f.relative_to(root).as_posix()}\0".encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def input_digest(path: str | os.PathLike[str] | None) -> str:
    """SHA-256 over the files the loader reads under ``path`` (a recording or a
    directory of recordings): each one's relative name, size and content; ``"simulated"``
    for ``None``."""
    if path is None:
        return "simulated"
    from trackfw.recording.schema import EXTENSIONS, METADATA_FILE, TABLES

    root = Path(path)
    h = hashlib.sha256()
    for d in _recording_dirs(root):
        names = [METADATA_FILE, *(f"{t}.{e}" for t in TABLES for e in EXTENSIONS)]
        for name in names:
            f = d / name
            if f.is_file():
                rel = os.path.relpath(f, root)
                h.update(f"{rel}\0{f.stat().st_size}\0".encode())
                h.update(sha256_file(f).encode())
    return h.hexdigest()


def invalidate(out: Path, outputs: Iterable[str] = ("metrics.csv",)) -> None:
    """Remove the manifest of an earlier run in ``out`` (first), then ``outputs`` (the
    files other tools take as a sign of a finished run)."""
    for name in (MANIFEST, *outputs):
        p = out / name
        if p.is_file() or p.is_symlink():
            p.unlink()


def write_manifest(out: Path, outputs: Iterable[str], config_text: str, input_sha: str,
                   code_sha: str | None = None) -> Path:
    """``out/manifest.json`` listing ``outputs`` (names in ``out``) with their size and
    hash, the config's and the input's hashes and, given, the code's
    (:func:`code_digest`); written atomically, last."""
    files = {}
    for name in outputs:
        p = out / name
        files[name] = {"bytes": p.stat().st_size, "sha256": sha256_file(p)}
    doc = {"format": FORMAT, "version": VERSION, "config_sha256": sha256_text(config_text),
           "input_sha256": input_sha, "outputs": files}
    if code_sha is not None:
        doc["code_sha256"] = code_sha
    return write_atomic(out / MANIFEST,
                        lambda p: p.write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n"))


def _read(out: Path) -> dict[str, Any] | None:
    try:
        doc = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT or doc.get("version") != VERSION:
        return None
    if not isinstance(doc.get("outputs"), dict) or not doc["outputs"]:
        return None
    return doc


def verify(out: Path, config_text: str | None = None, input_sha: str | None = None,
           code_sha: str | None = None) -> bool:
    """Whether ``out`` holds a complete run: a manifest whose every output exists with
    its size and hash, for this config (``config_text``), input (``input_sha``) and code
    (``code_sha``: a manifest without one does not match) when given."""
    doc = _read(out)
    if doc is None:
        return False
    if config_text is not None and doc.get("config_sha256") != sha256_text(config_text):
        return False
    if input_sha is not None and doc.get("input_sha256") != input_sha:
        return False
    if code_sha is not None and doc.get("code_sha256") != code_sha:
        return False
    for name, entry in doc["outputs"].items():
        p = out / str(name)
        if not isinstance(entry, dict) or Path(str(name)).name != str(name):
            return False
        try:
            if not p.is_file() or p.stat().st_size != entry.get("bytes") \
                    or sha256_file(p) != entry.get("sha256"):
                return False
        except OSError:
            return False
    return True
