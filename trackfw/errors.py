"""User-facing errors, and the one message policy of the project.

Every error caused by a user's input (a recording, a config, a command-line argument,
the file system) is raised as a subclass of :class:`TrackfwError`. Its message names
the file or the field and the offending value, and it is **one line of at most about
200 characters**: :class:`TrackfwError` collapses any line break or run of white space
and cuts a longer message with an ellipsis (:func:`one_line`); a value shown in a
message goes through :func:`clip`, a bounded ``repr`` that never walks more than a few
elements of a container (a hostile value costs nothing to show). The command-line apps
catch :class:`TrackfwError`, print the message on one line to stderr and exit with
status 2, without a traceback; Ctrl-C exits 130 with one line (trackfw.cli.common).
Anything else escaping is a bug in trackfw.
"""

from __future__ import annotations

import logging
import reprlib

__all__ = ["MESSAGE_LIMIT", "VALUE_LIMIT", "ConfigError", "FrameError", "RecordingError",
           "TrackfwError", "announce", "clip", "one_line"]

MESSAGE_LIMIT = 200
"""Characters of a message (after the file, column and row of a :class:`RecordingError`)."""
VALUE_LIMIT = 60
"""Characters of one value shown in a message (:func:`clip`)."""
_PATH_LIMIT = 120
_SCAN_LIMIT = 100_000     # characters of a message examined at all

_repr = reprlib.Repr()
_repr.maxlevel = 3
_repr.maxlist = _repr.maxtuple = _repr.maxset = _repr.maxfrozenset = _repr.maxdeque = 6
_repr.maxdict = 4
_repr.maxstring = VALUE_LIMIT
_repr.maxother = VALUE_LIMIT
_repr.maxlong = 30


def one_line(text: object, limit: int = MESSAGE_LIMIT) -> str:
    """``text`` on one line (white space collapsed), cut to ``limit`` characters with an
    ellipsis."""
    s = str(text)
    if len(s) > _SCAN_LIMIT:
        s = s[:_SCAN_LIMIT]
    s = " ".join(s.split())
    return s if len(s) <= limit else s[:limit - 1].rstrip() + "…"


def clip(value: object, limit: int = VALUE_LIMIT) -> str:
    """A bounded ``repr`` of ``value`` for a message: at most a few elements of each
    container, three levels deep, ``limit`` characters, one line."""
    item = getattr(value, "item", None)   # a numpy scalar is shown as a Python number
    if callable(item) and getattr(value, "shape", None) == ():
        try:
            value = item()
        except (TypeError, ValueError):
            pass
    try:
        shown = _repr.repr(value)
    except Exception:      # a hostile __repr__: name the type only
        shown = f"<{type(value).__name__}>"
    return one_line(shown, limit)


def _clip_path(path: str) -> str:
    path = one_line(path, 10 * _PATH_LIMIT)
    return path if len(path) <= _PATH_LIMIT else "…" + path[-(_PATH_LIMIT - 1):]


class TrackfwError(Exception):
    """Base of all user-facing errors; ``str(err)`` is the complete message: one line of
    at most :data:`MESSAGE_LIMIT` characters."""

    def __init__(self, message: object = "") -> None:
        super().__init__(one_line(message))


class RecordingError(TrackfwError):
    """A recording does not follow the recording format (docs/recording.md).

    The message names the file, the column and the first bad row; the location is
    kept whole (a long path is cut at its start), the rest follows the message policy.
    """

    def __init__(self, file: str, message: str, *, column: str | None = None,
                 row: int | None = None) -> None:
        where = _clip_path(str(file))
        if column is not None:
            where += f", column {clip(str(column))}"
        if row is not None:
            where += f", row {row}"
        Exception.__init__(self, f"{where}: {one_line(message)}")
        self.file = str(file)
        self.column = column
        self.row = row


class FrameError(TrackfwError):
    """A :class:`~trackfw.frames.SensorFrame` built with a wrong shape, type or a
    non-finite value (the library's input types validate their arrays)."""


class ConfigError(TrackfwError):
    """A configuration value is missing, of the wrong type or out of range.

    The message names the field (dotted path) and the value.
    """


def announce(logger: logging.Logger, error: TrackfwError, strict: bool = False) -> None:
    """A skip or an empty result: a warning (one line), or with ``strict`` the error
    itself (``trackfw-run data.strict=true``: every warning of the loader policy stops
    the run)."""
    if strict:
        raise error
    logger.warning("%s", error)
