"""Benchmark pointing recognition: the pure-Python core and the full mediapipe pipeline.

core: geometry + gesture timing + voting + scoring (`PointingPipeline.step`) on the
synthetic benchmark's keypoints and detections, pinned to one CPU core. Target: >= 5,000
frames/s. Generating the keypoints is not timed.

mediapipe: a 640x480 video drawn by code (a pointing hand that comes up, holds and goes,
two object boxes) is written to a temporary file and run through `VideoProvider`: decoding,
mediapipe Pose + Hands, the pipeline and file detections -- everything `dialog-agent point`
does except annotation. Pinned to --cores cores (default 2). Goal: >= 15 frames/s.
Also times Pose alone and Hands alone, since a method that needs only one (forearm: pose)
can skip the other.

    python scripts/bench_pointing.py [--frames 20000] [--method forefinger] [--no-mediapipe]
    dialog-agent bench pointing [same options]
"""
from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

from dialog_agent.bench.support import BenchError, script_main
from dialog_agent.flag_ranges import MAX_MARGIN, count, float_in, int_in, threads


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--frames", type=count(1, 10**7), default=20000, help="frames for the core timing")
    parser.add_argument("--method", default="forefinger", help="pointing line method")
    parser.add_argument("--margin", type=float_in(0, MAX_MARGIN), default=20.0, help="margin around the line, pixels")
    parser.add_argument("--video-frames", type=count(1, 10**5), default=150, help="frames of the drawn mediapipe video")
    parser.add_argument("--cores", type=threads(), default=2, help="CPU cores for the mediapipe timing")
    parser.add_argument("--hand-model", type=int_in(0, 1), default=1,
                        help="mediapipe hand model complexity (0 lite, 1 full; both ship in the wheel)")
    parser.add_argument("--no-mediapipe", action="store_true", help="time the core only")
    parser.add_argument("--json", type=Path, default=None, help="also write the numbers here")


_ALL_CPUS = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []


def _pin(cores: int) -> str:
    """Pin this process to `cores` CPUs (Linux); returns which, for the report."""
    if not hasattr(os, "sched_setaffinity"):
        return "unpinned"
    available = _ALL_CPUS
    chosen = set(available[: max(1, cores)])
    os.sched_setaffinity(0, chosen)
    return ",".join(str(c) for c in sorted(chosen))


def bench_core(frames: int, method: str, margin: float) -> dict:
    from dialog_agent.perception.video.pipeline import PointingPipeline
    from dialog_agent.perception.video.synthetic import FPS, HEIGHT, WIDTH, generate

    sequences = []
    total = 0
    seed = 0
    while total < frames:  # enough sequences for the frame count (not timed)
        batch = generate(20, seed=1000 + seed)
        seed += 1
        sequences += batch
        total += sum(len(s.frames) for s in batch)
    from dialog_agent.perception.video.gesture import GestureConfig

    done = 0
    start = time.perf_counter()
    for seq in sequences:
        pipe = PointingPipeline(WIDTH, HEIGHT, method=method, margin=margin, gesture=GestureConfig(fps=FPS))
        dets = seq.detections
        for index, keypoints in enumerate(seq.frames):
            pipe.step(keypoints, lambda index=index: dets[index])
        pipe.finish()
        done += len(seq.frames)
    seconds = time.perf_counter() - start
    return {"frames": done, "seconds": round(seconds, 3), "frames_per_s": round(done / seconds, 1)}


def _drawn_video(folder: Path, count: int) -> tuple[Path, Path]:
    import cv2
    import numpy as np

    from dialog_agent.perception.video.render import draw_boxes, index_axis, pointing_frame

    wrist = (320.0, 300.0)
    tip, d = index_axis(wrist, 35.0, -30.0)
    target = [tip[0] + 110 * d[0] - 25, tip[1] + 110 * d[1] - 25, tip[0] + 110 * d[0] + 25, tip[1] + 110 * d[1] + 25]
    other = [480.0, 60.0, 540.0, 120.0]
    path = folder / "pointing.mp4"
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), 30.0, (640, 480))
    for i in range(count):
        phase = i % 60  # 60-frame cycle: up (10), hold (30), away (10), empty (10)
        if phase < 10:
            frame = pointing_frame(boxes=[target, other], center=(wrist[0], wrist[1] + 8 * (10 - phase)))
        elif phase < 40:
            frame = pointing_frame(boxes=[target, other], center=wrist)
        elif phase < 50:
            frame = pointing_frame(boxes=[target, other], center=(wrist[0], wrist[1] + 8 * (phase - 39)))
        else:
            frame = draw_boxes(np.full((480, 640, 3), 60, np.uint8), [target, other])
        writer.write(frame)
    writer.release()
    dets = folder / "dets.json"
    dets.write_text(json.dumps({"width": 640, "height": 480, "frames": [
        [{"label": "cup", "bbox": target}, {"label": "book", "bbox": other}]] * count}))
    return path, dets


def bench_mediapipe(count: int, hand_model: int = 1) -> dict:
    import cv2

    from dialog_agent.perception.video.detectors import FileDetections
    from dialog_agent.perception.video.keypoints import MediapipeKeypoints
    from dialog_agent.perception.video.provider import VideoProvider

    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        path, dets = _drawn_video(Path(tmp), count)
        provider = VideoProvider(str(path), detector=FileDetections(dets), frame_dir=tmp,
                                 keypoints=MediapipeKeypoints(video=True, hand_model_complexity=hand_model))
        provider.keypoint_source()  # build the models before timing
        start = time.perf_counter()
        frames = sum(1 for _ in provider.frames())
        seconds = time.perf_counter() - start
        results["full"] = {"frames": frames, "seconds": round(seconds, 3),
                           "frames_per_s": round(frames / seconds, 1),
                           "gestures": len(provider.updates())}
        provider.close()
        capture = cv2.VideoCapture(str(path))
        rgb_frames = []
        while True:
            ok, frame = capture.read()
            if not ok:
                break
            rgb_frames.append(frame[..., ::-1].copy())
        capture.release()
        for name, kwargs in (("pose_only", {"use_hands": False}), ("hands_only", {"use_pose": False})):
            source = MediapipeKeypoints(video=True, hand_model_complexity=hand_model, **kwargs)
            start = time.perf_counter()
            for rgb in rgb_frames:
                source(rgb)
            seconds = time.perf_counter() - start
            source.close()
            results[name] = {"frames": len(rgb_frames), "frames_per_s": round(len(rgb_frames) / seconds, 1)}
    return results


def run(args: argparse.Namespace) -> int:
    from dialog_agent.perception.video.pointing_lines import METHODS

    if args.method not in METHODS:
        raise BenchError(f"--method {args.method!r} is unknown; choose from {', '.join(METHODS)}")
    if args.frames < 100 or args.video_frames < 20 or args.cores < 1:
        raise BenchError("--frames must be >= 100, --video-frames >= 20, --cores >= 1")
    results: dict = {}
    cpus = _pin(1)
    results["core"] = {**bench_core(args.frames, args.method, args.margin), "cpus": cpus,
                       "method": args.method, "margin": args.margin}
    core = results["core"]
    print(f"core (geometry + timing + voting + scoring), 1 core [{cpus}], {args.method} "
          f"margin {args.margin:g}: {core['frames']} frames in {core['seconds']:.2f} s = "
          f"{core['frames_per_s']:,.0f} frames/s (target >= 5,000)")
    if not args.no_mediapipe:
        try:
            import cv2  # noqa: F401
            import mediapipe  # noqa: F401
        except ImportError:
            raise BenchError('mediapipe/OpenCV missing: pip install "dialog-agent[vision]" (or --no-mediapipe)') from None
        cpus = _pin(args.cores)
        results["mediapipe"] = {**bench_mediapipe(args.video_frames, args.hand_model), "cpus": cpus,
                                "hand_model": args.hand_model}
        mp = results["mediapipe"]
        print(f"mediapipe pipeline, 640x480, {args.cores} cores [{cpus}], hand model {args.hand_model}: "
              "decode + Pose + Hands + "
              f"pipeline = {mp['full']['frames_per_s']:.1f} frames/s (goal >= 15), "
              f"{mp['full']['gestures']} gestures in {mp['full']['frames']} frames")
        print(f"  Pose alone {mp['pose_only']['frames_per_s']:.1f} frames/s, "
              f"Hands alone {mp['hands_only']['frames_per_s']:.1f} frames/s")
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    return 0


def main(argv: list[str] | None = None) -> int:
    return script_main("bench_pointing.py", __doc__.splitlines()[0], add_arguments, run, argv)


if __name__ == "__main__":
    raise SystemExit(main())
