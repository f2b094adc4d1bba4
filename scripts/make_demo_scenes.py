"""Regenerate the demo scene files (JSON + PNG) in dialog_agent/scenes/ from the catalogue.

    python scripts/make_demo_scenes.py [--out DIR]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from dialog_agent.scenes import SCENES_DIR
from dialog_agent.scenes.catalog import DEMO_SCENES, IMAGE_SIZE, DemoScene
from dialog_agent.scenes.draw import render_scene


def scene_json(scene: DemoScene) -> dict:
    """The scene file contents (docs/scenes.md): image, objects, pointing, pointed."""
    return {
        "image": f"{scene.name}.png",
        "objects": [
            {"id": obj.id, "label": obj.label, "bbox": list(obj.bbox),
             "attributes": {"colour": obj.colour}}
            for obj in scene.objects
        ],
        "pointing": bool(scene.pointed),
        "pointed": list(scene.pointed),
    }


def format_scene(data: dict) -> str:
    """JSON with one object per line: easy to read and to edit by hand for a story."""
    objects = ",\n".join(f"    {json.dumps(obj)}" for obj in data["objects"])
    rest = {k: v for k, v in data.items() if k not in ("image", "objects")}
    tail = "".join(f',\n  "{k}": {json.dumps(v)}' for k, v in rest.items())
    return f'{{\n  "image": {json.dumps(data["image"])},\n  "objects": [\n{objects}\n  ]{tail}\n}}\n'


def write_scene(scene: DemoScene, out_dir: Path) -> tuple[Path, Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    png = out_dir / f"{scene.name}.png"
    render_scene(list(scene.objects), IMAGE_SIZE).save(png, optimize=True)
    json_path = out_dir / f"{scene.name}.json"
    json_path.write_text(format_scene(scene_json(scene)))
    return json_path, png


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=SCENES_DIR, help="output folder")
    args = parser.parse_args()
    for scene in DEMO_SCENES.values():
        json_path, png = write_scene(scene, args.out)
        print(f"{json_path}  {png} ({png.stat().st_size // 1024} KB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
