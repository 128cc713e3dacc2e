"""The recording format's constants and ``recording.yaml``: its schema, read and written.

:func:`parse_metadata` validates the content of ``recording.yaml`` (docs/recording.md,
"recording.yaml"): the format name and version, the sensors (:class:`SensorInfo`), the
ego's RTK antenna, the targets (:class:`TargetInfo`), and keeps any other key as
``extra``; each failure is one :class:`~trackfw.errors.RecordingError` naming the key
and the value. :func:`metadata_dict` is the inverse, the mapping
:func:`trackfw.recording.write_recording` dumps.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, ValidationError

from trackfw.errors import RecordingError, clip, one_line
from trackfw.recording.model import Recording, SensorInfo, TargetInfo
from trackfw.recording.velocity import conversion_requirements

__all__ = [
    "EXTENSIONS",
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "METADATA_FILE",
    "POLICIES",
    "REQUIRED_TABLES",
    "RESERVED_KEYS",
    "TABLES",
    "EgoInfo",
    "Metadata",
    "OnInvalidRows",
    "TableFormat",
    "metadata_dict",
    "parse_metadata",
    "pydantic_message",
]

FORMAT_NAME = "trackfw-recording"
FORMAT_VERSION = 1
METADATA_FILE = "recording.yaml"
TABLES = ("ego_rtk", "target_rtk", "odometry", "detections", "frames")
REQUIRED_TABLES = frozenset({"ego_rtk", "odometry", "detections", "frames"})
EXTENSIONS = ("parquet", "csv")
RESERVED_KEYS = frozenset({"format", "version", "name", "description", "sensors", "ego",
                            "targets"})
TableFormat = Literal["parquet", "csv"]
OnInvalidRows = Literal["error", "drop"]
POLICIES = ("error", "drop")


class EgoInfo(BaseModel):
    """``recording.yaml: ego``."""

    model_config = ConfigDict(frozen=True, extra="allow")

    rtk_antenna_m: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class Metadata:
    name: str
    description: str
    sensors: dict[str, SensorInfo]
    rtk_antenna_m: tuple[float, float]
    targets: dict[int, TargetInfo]
    extra: dict[str, object]


def pydantic_message(prefix: str, exc: ValidationError, model: type[BaseModel]) -> str:
    """One line naming each failing field by its dotted path, with the bad value."""
    parts = []
    for err in exc.errors():
        loc = ".".join([prefix, *(str(p) for p in err["loc"])])
        msg = str(err["msg"]).removeprefix("Value error, ")
        if err["loc"]:
            parts.append(f"{loc}: {one_line(msg, 120)}, got {clip(err.get('input'))}")
        else:
            # A model-level check; its message starts with the field it is about and
            # already names the value ("fov_deg must be ..., got [28.0, -28.0]").
            field = msg.split(" ", 1)[0]
            if field in model.model_fields:
                loc = f"{loc}.{field}"
            parts.append(f"{loc}: {msg}")
        if len(parts) == 3:        # the first few; the message is one line
            break
    return "; ".join(parts)


def _check_pair_finite(file: str, where: str, value: tuple[float, float]) -> None:
    if not all(math.isfinite(v) for v in value):
        raise RecordingError(file, f"{where}: must be two finite numbers, got {list(value)}")


def parse_metadata(data: object, file: str) -> Metadata:
    """Validate the content of ``recording.yaml`` (already parsed by ``yaml.safe_load``)."""
    if not isinstance(data, Mapping):
        raise RecordingError(file, f"must be a mapping (key: value), got {type(data).__name__}")
    fmt = data.get("format")
    if fmt != FORMAT_NAME:
        raise RecordingError(file, f"format: expected '{FORMAT_NAME}', got {clip(fmt)}")
    version = data.get("version")
    if isinstance(version, bool) or version != FORMAT_VERSION:
        raise RecordingError(file, f"version: unsupported version {clip(version)} "
                                   f"(this trackfw reads version {FORMAT_VERSION})")
    name = data.get("name")
    if name is None or isinstance(name, bool) or not isinstance(name, str | int | float):
        raise RecordingError(file, f"name: required free text, got {clip(name)}")
    description = data.get("description")
    if description is None:
        description = ""
    elif not isinstance(description, str):
        raise RecordingError(file, f"description: must be text, got {clip(description)}")

    raw_sensors = data.get("sensors")
    if not isinstance(raw_sensors, Mapping) or not raw_sensors:
        raise RecordingError(file, "sensors: must be a mapping with one entry per sensor, "
                                   f"got {clip(raw_sensors)}")
    sensors: dict[str, SensorInfo] = {}
    for key, value in raw_sensors.items():
        if isinstance(key, bool) or not isinstance(key, str | int) or str(key) == "":
            raise RecordingError(file, f"sensors: sensor names must be text, got {clip(key)}")
        sname = str(key)
        if sname in sensors:
            raise RecordingError(file, f"sensors: sensor {clip(sname)} is declared twice")
        try:
            info = SensorInfo.model_validate(value)
        except ValidationError as exc:
            msg = pydantic_message(f"sensors.{sname}", exc, SensorInfo)
            raise RecordingError(file, msg) from None
        missing = conversion_requirements(info.measures, info.velocity)
        if missing:
            raise RecordingError(file, f"sensors.{sname}.velocity: converting '{info.velocity}' "
                                       f"velocities of measures {list(info.measures)} to "
                                       f"relative_rate needs {missing} in measures")
        sensors[sname] = info

    raw_ego = data.get("ego")
    try:
        ego = EgoInfo.model_validate({} if raw_ego is None else raw_ego)
    except ValidationError as exc:
        raise RecordingError(file, pydantic_message("ego", exc, EgoInfo)) from None
    _check_pair_finite(file, "ego.rtk_antenna_m", ego.rtk_antenna_m)

    raw_targets = data.get("targets")
    targets: dict[int, TargetInfo] = {}
    if raw_targets is not None:
        if not isinstance(raw_targets, Mapping):
            raise RecordingError(file, f"targets: must be a mapping keyed by target_id, "
                                       f"got {clip(raw_targets)}")
        for key, value in raw_targets.items():
            try:
                if isinstance(key, bool) or isinstance(key, float):
                    raise ValueError
                tid = int(key)
            except (TypeError, ValueError):
                raise RecordingError(file, f"targets: keys are integer target ids, "
                                           f"got {clip(key)}") from None
            try:
                tinfo = TargetInfo.model_validate({} if value is None else value)
            except ValidationError as exc:
                msg = pydantic_message(f"targets.{tid}", exc, TargetInfo)
                raise RecordingError(file, msg) from None
            _check_pair_finite(file, f"targets.{tid}.reference_offset_m",
                               tinfo.reference_offset_m)
            targets[tid] = tinfo

    extra: dict[str, object] = {k: v for k, v in data.items() if k not in RESERVED_KEYS}
    if ego.model_extra:
        extra["ego"] = dict(ego.model_extra)
    return Metadata(name=str(name), description=description, sensors=sensors,
                     rtk_antenna_m=ego.rtk_antenna_m, targets=targets, extra=extra)


def metadata_dict(rec: Recording) -> dict[str, Any]:
    """The ``recording.yaml`` mapping of ``rec`` (plain lists, dicts and scalars)."""
    meta: dict[str, Any] = {"format": FORMAT_NAME, "version": FORMAT_VERSION, "name": rec.name}
    if rec.description:
        meta["description"] = rec.description
    meta["sensors"] = {name: info.model_dump(mode="json") for name, info in rec.sensors.items()}
    ego_extra = rec.extra_metadata.get("ego", {})
    meta["ego"] = {"rtk_antenna_m": [float(v) for v in rec.rtk_antenna_m],
                   **(dict(ego_extra) if isinstance(ego_extra, Mapping) else {})}
    if rec.targets:
        meta["targets"] = {int(tid): info.model_dump(mode="json")
                           for tid, info in sorted(rec.targets.items())}
    for key, value in rec.extra_metadata.items():
        if key not in RESERVED_KEYS:
            meta[key] = value
    return meta
