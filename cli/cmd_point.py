"""`dialog-agent point VIDEO`: pointing recognition on a video, optionally annotated."""
from __future__ import annotations

import json
from pathlib import Path

from cli.errors import CliError
from dialog_agent.flag_ranges import MAX_MARGIN, count, float_in, int_in


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "point",
        help="recognise pointing gestures in a video (needs the vision extra)",
        description="Runs keypoints (mediapipe), gesture timing, the pointing line and the "
        "object detector (only while pointing) on VIDEO, prints each recognised gesture "
        "with its candidates and scores, and with --out writes the annotated frames.",
    )
    parser.add_argument("video", help="video file, or a camera index such as 0")
    parser.add_argument("--out", default=None, help="write the annotated video here (.mp4)")
    parser.add_argument("--method", default="forefinger", help="pointing line: forefinger, forearm, eye, nose, shoulder")
    parser.add_argument("--margin", type=float_in(0, MAX_MARGIN), default=0.0, help="margin around the line in pixels (the '+' of Constantin et al.)")
    parser.add_argument("--detections", default=None, help="per-frame detections JSON (see perception/video/detectors.py)")
    parser.add_argument("--weights", default=None, help="YOLO weights (.onnx) for ultralytics; needs the yolo extra")
    parser.add_argument("--hand-model", type=int_in(0, 1), default=1,
                        help="mediapipe hand model: 1 full (default), 0 lite (faster)")
    parser.add_argument("--max-frames", type=count(), default=None, help="stop after this many frames (cameras)")
    parser.add_argument("--json", action="store_true", help="print the gestures as JSON")
    parser.set_defaults(func=run)


def run(args) -> int:
    from dialog_agent.perception.video.detectors import DetectionsError, FileDetections, UltralyticsDetector
    from dialog_agent.perception.video.pointing_lines import METHODS
    from dialog_agent.perception.video.provider import VideoProvider, VideoSourceError, parse_source

    if args.method not in METHODS:
        raise CliError(f"--method {args.method!r} is unknown; choose from {', '.join(METHODS)}")
    if args.margin < 0:
        raise CliError("--margin must be >= 0")
    if args.detections and args.weights:
        raise CliError("give --detections or --weights, not both")
    if args.max_frames is not None and args.max_frames < 1:
        raise CliError("--max-frames must be at least 1")
    source = parse_source(args.video)
    try:
        detector = None
        if args.detections:
            detector = FileDetections(args.detections)
        elif args.weights:
            detector = UltralyticsDetector(args.weights)
        provider = VideoProvider(source, method=args.method, margin=args.margin, detector=detector,
                                 hand_model=args.hand_model)
        try:
            provider.keypoint_source()  # build the estimator now: a missing extra is one line
        except VideoSourceError:
            provider.close()
            raise
    except (VideoSourceError, DetectionsError) as error:
        raise CliError(str(error)) from None
    try:
        return _run(args, provider)
    finally:
        provider.close()


def _run(args, provider) -> int:
    import cv2

    from dialog_agent.perception.video.annotate import annotate

    writer = None
    if args.out:
        out = Path(args.out)
        if not out.parent.is_dir():
            raise CliError(f"--out {out}: folder {out.parent} does not exist")
        writer = cv2.VideoWriter(str(out), cv2.VideoWriter_fourcc(*"mp4v"), provider.fps,
                                 (provider.width, provider.height))
        if not writer.isOpened():
            raise CliError(f"--out {out}: cannot write a video there (use a .mp4 name)")
    gestures = []
    chosen: tuple = ()
    frames = 0
    try:
        for frame in provider.frames():
            frames += 1
            result = frame.report.result
            if result is not None and result.final:
                chosen = result.candidates
                gestures.append({
                    "time": round(frame.time, 3), "hold_start_frame": result.hold_start,
                    "hold_frames": result.hold_frames, "arm": result.side,
                    "candidates": [{"id": c.id, "label": c.label, "bbox": [round(v, 1) for v in c.bbox],
                                    "score": round(c.score, 4)} for c in result.candidates],
                })
            if writer is not None:
                writer.write(annotate(frame.bgr, frame.keypoints, frame.report, chosen))
            if args.max_frames and frames >= args.max_frames:
                break
    finally:
        if writer is not None:
            writer.release()
    for update in provider.updates()[len(gestures):]:  # a hold still running at the end
        gestures.append({"time": round(update.at, 3), "arm": None, "candidates": [
            {"id": c.id, "label": c.label, "bbox": list(c.bbox), "score": c.score} for c in update.candidates]})
    if args.json:
        print(json.dumps({"video": str(args.video), "frames": frames, "gestures": gestures,
                          "error": provider.error}, indent=2))
    else:
        if not gestures:
            print(f"no pointing recognised in {args.video} ({frames} frames)")
        for g in gestures:
            labels = ", ".join(f"{c['label']} ({c['score']:.2f})" for c in g["candidates"]) or "no object on the line"
            print(f"{g['time']:7.2f}s  pointing ({g['arm'] or '?'} arm): {labels}")
        if provider.error:
            print(f"warning: {provider.error}")
    return 0
