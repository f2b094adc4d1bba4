"""Regenerate the workbench domain's demo scenes (JSON + PNG) from the catalogue below.

    python scripts/make_workbench_scenes.py [--out DIR]

The scenes are drawn like the kitchen's (scripts/make_demo_scenes.py, the same painter, the
same file layout): a bench top with each object a block of one clear colour, so the
attribute clarifier has real pixels to read ("the red one"). Boxes are in pixels of a
640x480 picture; each scene is built for one kind of ambiguity a story tells about.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from dialog_agent.scenes.catalog import DemoScene, scene_object

sys.path.insert(0, str(Path(__file__).resolve().parent))
from make_demo_scenes import write_scene  # noqa: E402

DEFAULT_OUT = Path(__file__).resolve().parents[1] / "dialog_agent" / "domains" / "workbench" / "scenes"


WORKBENCH_SCENES: tuple[DemoScene, ...] = (
    # The done-when scene: two screwdrivers of different colours and a drill.
    DemoScene("drill_and_screwdrivers", (
        scene_object(1, "screwdriver", "red", (90, 320, 280, 350)),
        scene_object(2, "screwdriver", "yellow", (320, 320, 510, 350)),
        scene_object(3, "drill", "blue", (230, 130, 410, 270)),
    ), pointed=(1, 2)),
    # A bench with a toolbox, pliers, a wrench, a battery and a parts box.
    DemoScene("toolbox_bench", (
        scene_object(1, "toolbox", "red", (30, 140, 250, 290)),
        scene_object(2, "pliers", "blue", (290, 320, 400, 360)),
        scene_object(3, "wrench", "grey", (430, 325, 600, 350)),
        scene_object(4, "battery", "black", (300, 200, 370, 260)),
        scene_object(5, "box", "white", (420, 150, 600, 280)),
    ), pointed=(2, 3)),
    # Two batteries, a cable and a drill: which battery, charge what.
    DemoScene("two_batteries", (
        scene_object(1, "battery", "black", (80, 300, 160, 370)),
        scene_object(2, "battery", "green", (200, 300, 280, 370)),
        scene_object(3, "cable", "orange", (400, 320, 520, 380)),
        scene_object(4, "drill", "yellow", (360, 140, 540, 290)),
    ), pointed=(1, 2)),
)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output folder")
    args = parser.parse_args()
    for scene in WORKBENCH_SCENES:
        json_path, png = write_scene(scene, args.out)
        print(f"{json_path}  {png} ({png.stat().st_size // 1024} KB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
