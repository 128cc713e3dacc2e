"""``trackfw-convert``: convert a data set or a log into a trackfw recording.

::

    trackfw-convert udacity data/udacity/obj_pose-laser-radar-synthetic-input.txt drives/udacity
    trackfw-convert kitti KITTI/label_02/0001.txt drives/kitti-0001 \
        --poses KITTI/poses/0001.txt --simulate lidar
    trackfw-convert kitti LABELS OUT_DIR --oxts KITTI/oxts/0001.txt --detections DET/0001.txt
    trackfw-convert rosbag drive.bag drives/drive --map map.yaml
    trackfw-convert objectlist export.csv drives/export --map ars

``udacity``: the Udacity CarND lidar/radar fusion log, both variants
(``trackfw.convert.udacity``); ``kitti``: one KITTI tracking sequence
(``trackfw.convert.kitti``); ``rosbag``: a ROS 1 bag, a ROS 2 sqlite3 bag or an MCAP bag,
read by a map file (``trackfw.convert.rosbag``); ``objectlist``: a wide object-list CSV
export of a CAN logger, read by a map file (``trackfw.convert.objectlist``). The
recording is validated and written atomically; a one-line summary is printed. A bad
input (missing or malformed file, unknown topic, field path or column, existing output
without ``--overwrite``, bad argument) prints ``trackfw-convert: error: <message>`` on
one line and exits with status 2, without a traceback and without writing anything.
"""

from __future__ import annotations

import argparse
import sys
from typing import NoReturn

from trackfw.errors import TrackfwError

PROG = "trackfw-convert"


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line (``trackfw-convert: error: ...``) and exit status 2."""

    def error(self, message: str) -> NoReturn:
        print(f"{PROG}: error: {message} (see {PROG} --help)", file=sys.stderr)
        sys.exit(2)


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("out_dir", help="the recording directory to create")
    p.add_argument("--format", choices=("parquet", "csv"), default="parquet",
                   help="table storage (default parquet)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace an existing non-empty OUT_DIR")
    p.add_argument("--name", default=None, help="recording name")


def _pair(text: str) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected two numbers A,B, got {text!r}") from None
    return a, b


def _option(text: str) -> tuple[str, object]:
    import yaml

    key, sep, value = text.partition("=")
    if not sep or not key:
        raise argparse.ArgumentTypeError(f"expected KEY=VALUE, got {text!r}")
    return key, yaml.safe_load(value)


def _parser() -> argparse.ArgumentParser:
    ap = _Parser(prog=PROG, description="Convert a data set or a log into a trackfw "
                                        "recording (docs/recording.md, docs/usage.md).")
    sub = ap.add_subparsers(dest="source", required=True, metavar="SOURCE")
    ud = sub.add_parser("udacity", help="the Udacity CarND lidar/radar fusion log",
                        description="Convert the Udacity CarND lidar/radar log (L/R lines; "
                                    "the current variant with yaw ground truth or the "
                                    "earlier one without) into a recording: sensors at rest "
                                    "at the origin, lidar [x, y], radar [range, azimuth, "
                                    "range_rate], the log's ground truth as target 0.")
    ud.add_argument("file", help="the tab-separated log, e.g. "
                                 "data/udacity/obj_pose-laser-radar-synthetic-input.txt")
    _common(ud)

    ki = sub.add_parser("kitti", help="one KITTI tracking sequence",
                        description="Convert one KITTI tracking sequence: targets from the "
                                    "labels, ego motion from a pose file or OXTS, detections "
                                    "from a detector file or simulated. t = frame / 10 s.")
    ki.add_argument("labels", help="the sequence's label file, label_02/NNNN.txt")
    _common(ki)
    ego = ki.add_mutually_exclusive_group(required=True)
    ego.add_argument("--poses", help="pose file: a 3x4 row-major camera-to-world matrix a line")
    ego.add_argument("--oxts", help="the sequence's OXTS file, oxts/NNNN.txt")
    src = ki.add_mutually_exclusive_group(required=True)
    src.add_argument("--detections", help="a detector's output in the KITTI tracking "
                                          "format (track id -1, score last)")
    src.add_argument("--simulate", choices=("lidar", "radar"),
                     help="simulate the detections from the labels with the calibrated "
                          "error model of trackfw.simulate (lidar: [x, y]; radar: "
                          "[x, y, vx, vy])")
    ki.add_argument("--simulate-option", type=_option, action="append", default=[],
                    metavar="KEY=VALUE", help="a field of the simulated sensor's config "
                                              "(trackfw.simulate.LidarConfig / RadarConfig), "
                                              "e.g. clutter_per_frame=2; repeatable")
    ki.add_argument("--seed", type=int, default=0, help="seed of the simulated detections")
    ki.add_argument("--classes", default="Car",
                    help="comma-separated KITTI classes kept as targets and detections "
                         "(default Car)")
    ki.add_argument("--sensor", default=None,
                    help="the sensor's name (default: radar with --simulate radar, else lidar)")
    ki.add_argument("--fov-deg", type=_pair, default=None, metavar="LO,HI",
                    help="the sensor's azimuth interval (default -41,41: the camera's)")
    ki.add_argument("--max-range-m", type=float, default=100.0,
                    help="the sensor's range (default 100)")
    ki.add_argument("--oxts-antenna-m", type=_pair, default=None, metavar="X,Y",
                    help="the OXTS unit in the camera's ego frame (default -1.08,0.32)")

    rb = sub.add_parser("rosbag", help="a ROS 1 bag, ROS 2 bag (sqlite3) or MCAP bag",
                        description="Convert a ROS bag with rosbags (no ROS installation) "
                                    "by a map file naming the topics and fields.")
    rb.add_argument("bag", help="a ROS 1 .bag file, a ROS 2 bag directory, or a .db3/.mcap file")
    _common(rb)
    rb.add_argument("--map", required=True, dest="map_file", metavar="MAP.yaml",
                    help="the map file (docs/usage.md)")

    ol = sub.add_parser("objectlist", help="a wide object-list CSV export (CAN logger)",
                        description="Convert a wide object-list CSV (one column per slot and "
                                    "signal) by a map file.")
    ol.add_argument("file", help="the CSV export")
    _common(ol)
    ol.add_argument("--map", required=True, dest="map_file", metavar="MAP.yaml",
                    help="the map file, or 'ars' for the shipped Continental ARS map")
    return ap


def _convert(args: argparse.Namespace) -> tuple[object, str]:
    """The recording and the summary's note."""
    if args.source == "udacity":
        from trackfw.convert import udacity_recording

        rec = udacity_recording(args.file, args.name)
        variant = rec.extra_metadata["udacity_variant"]
        note = ("current variant: L 10 / R 11 fields, with yaw and yaw-rate ground truth"
                if variant == "current" else
                "earlier variant: L 8 / R 9 fields, no yaw or yaw-rate ground truth")
        return rec, note
    if args.source == "kitti":
        from trackfw.convert.kitti import KITTI_FOV_DEG, KITTI_OXTS_ANTENNA_M, kitti_recording

        rec = kitti_recording(
            args.labels, poses=args.poses, oxts=args.oxts, detections=args.detections,
            simulate=args.simulate, simulate_options=dict(args.simulate_option),
            seed=args.seed, classes=tuple(c.strip() for c in args.classes.split(",")),
            sensor=args.sensor, fov_deg=args.fov_deg or KITTI_FOV_DEG,
            max_range_m=args.max_range_m,
            oxts_antenna_m=args.oxts_antenna_m or KITTI_OXTS_ANTENNA_M, name=args.name)
        n_targets = 0 if rec.target_rtk is None else rec.target_rtk["target_id"].nunique()
        return rec, f"{n_targets} targets, {len(rec.detections)} detections"
    if args.source == "rosbag":
        from trackfw.convert.rosbag import bag_recording

        rec = bag_recording(args.bag, args.map_file, name=args.name)
        return rec, f"{len(rec.detections)} detections"
    from trackfw.convert.objectlist import objectlist_recording

    rec = objectlist_recording(args.file, args.map_file, name=args.name)
    return rec, f"{len(rec.detections)} objects"


def main(argv: list[str] | None = None) -> None:
    """Entry point of ``trackfw-convert``."""
    args = _parser().parse_args(argv)
    from trackfw.recording import Recording, write_recording

    try:
        rec, note = _convert(args)
        assert isinstance(rec, Recording)
        path = write_recording(rec, args.out_dir, args.format, overwrite=args.overwrite)
    except TrackfwError as err:
        message = str(err).replace("pass overwrite=True", "pass --overwrite")
        print(f"{PROG}: error: {message}", file=sys.stderr)
        sys.exit(2)
    except ModuleNotFoundError as err:
        extra = "logs" if err.name == "rosbags" else None
        hint = (f"pip install 'trackfw[{extra}]'" if extra else f"pip install {err.name}")
        print(f"{PROG}: error: {args.source} needs the package {err.name!r} ({hint})",
              file=sys.stderr)
        sys.exit(2)
    except OSError as err:
        print(f"{PROG}: error: {err.filename or args.out_dir}: {err.strerror or err}",
              file=sys.stderr)
        sys.exit(2)
    counts = rec.frames.groupby("sensor").size()
    frames = " + ".join(f"{n} {s}" for s, n in counts.items())
    print(f"wrote {path} ({frames} frames, {rec.duration_s:.2f} s; {note})")


if __name__ == "__main__":
    main()
