"""The scenes of a run's sources: the tracker's output and the raw sensors with ids."""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numpy as np
import pandas as pd

from trackfw.errors import RecordingError
from trackfw.evaluation.mot.config import MotConfig
from trackfw.evaluation.mot.scene import MotScene
from trackfw.evaluation.mot.truth import scene_from_recording
from trackfw.recording.model import Recording

__all__ = ["identified_sensors", "sensor_scene", "tracks_scene"]

logger = logging.getLogger(__name__)


def tracks_scene(recording: Recording, frame_t: np.ndarray, tracks: pd.DataFrame,
                 sensors: Sequence[str], config: MotConfig | None = None) -> MotScene:
    """The scene of a tracker's output on one recording.

    Parameters
    ----------
    recording : Recording
        The drive, with ``target_rtk``.
    frame_t : ndarray, shape (F,)
        Time of every output frame (``run_tracker``'s ``output_frames.t``).
    tracks : DataFrame
        The reported tracks (confirmed and coasting): ``output_frame, track_id, x, y``.
    sensors : sequence of str
        The sensors the tracker was fed (their coverage decides which objects count).
    config : MotConfig, optional
    """
    return scene_from_recording(
        recording, frame_t, tracks["output_frame"].to_numpy(dtype=np.int64),
        tracks["track_id"].to_numpy(dtype=np.int64),
        tracks[["x", "y"]].to_numpy(dtype=np.float64), sensors, config)


def identified_sensors(recording: Recording) -> list[str]:
    """Sensors whose every detection carries an ``object_id >= 0`` (the sensor's own track
    id), in the order of ``recording.yaml``; only these can be scored as multi-object
    sources."""
    det = recording.detections
    if "object_id" not in det.columns:
        return []
    oid = pd.to_numeric(det["object_id"], errors="coerce").to_numpy(dtype=np.float64)
    has = np.isfinite(oid) & (oid >= 0)
    sensor = det["sensor"].astype(str).to_numpy()
    out = []
    for name in recording.sensors:
        rows = sensor == name
        if rows.any() and has[rows].all():
            out.append(name)
    return out


def _positions(recording: Recording, sensor: str, det: pd.DataFrame) -> np.ndarray:
    measures = set(recording.sensors[sensor].measures)
    if {"x", "y"} <= measures:
        return det[["x", "y"]].to_numpy(dtype=np.float64)
    if {"range", "azimuth"} <= measures:
        r = det["range"].to_numpy(dtype=np.float64)
        a = det["azimuth"].to_numpy(dtype=np.float64)
        return np.stack([r * np.cos(a), r * np.sin(a)], axis=1)
    raise RecordingError(str(recording.path or recording.name), f"sensor '{sensor}' measures "
                         f"{list(measures)}: no position to score")


def sensor_scene(recording: Recording, sensor: str,
                 config: MotConfig | None = None) -> MotScene:
    """The scene of one raw sensor's object lists (ids: ``detections.object_id``), scored
    inside that sensor's own coverage.

    Raises
    ------
    RecordingError
        If the sensor does not report positions (x, y or range, azimuth), or repeats an
        ``object_id`` within one frame.
    """
    fr = recording.frames[recording.frames["sensor"].astype(str) == sensor]
    fr = fr.sort_values("frame", kind="stable")
    counters = fr["frame"].to_numpy(dtype=np.int64)
    frame_t = fr["t"].to_numpy(dtype=np.float64)
    det = recording.detections[recording.detections["sensor"].astype(str) == sensor]
    pos = np.searchsorted(counters, det["frame"].to_numpy(dtype=np.int64))
    oid = det["object_id"].to_numpy(dtype=np.float64).astype(np.int64)
    key = pd.DataFrame({"f": pos, "id": oid})
    dup = key.duplicated()
    if dup.any():
        k = int(np.flatnonzero(dup.to_numpy())[0])
        raise RecordingError(str(recording.path or recording.name) + "/detections",
                             f"sensor '{sensor}' frame {int(counters[pos[k]])} repeats "
                             f"object_id {int(oid[k])}", column="object_id")
    return scene_from_recording(recording, frame_t, pos, oid,
                                _positions(recording, sensor, det), [sensor], config)
