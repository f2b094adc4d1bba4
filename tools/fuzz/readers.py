"""Seeded fuzzing of the readers: predict sources, stories, scenes, model directories (the
scratch T5's here, the default MiniLM's in minilm_dirs.py), flags, store rows and pages
(store_rows.py).

Each reader gets inputs made from real seeds (the stories, the demo scenes, the embedded
checkpoint's config) by random mutations: hostile characters, spans deleted or repeated,
values swapped for hostile ones (nan, huge numbers, deep nesting, wrong types), YAML aliases,
other encodings. A reader passes when every input is either accepted or refused with its own
one-line error, never a traceback; predict must also keep one output line per input line and
write only grammatical targets. Every accepted scene is also drawn as the chat draws it, and
every accepted story is run against the real manager and reported (terminal and JUnit);
the numeric flags are in flags.py. The test suite runs a few hundred inputs;
`python -m tools.fuzz readers` runs ten thousand per reader and prints the table.
"""
from __future__ import annotations

import copy
import io
import json
import os
import random
import sys
import tempfile
import time
import traceback
from pathlib import Path
from typing import Any, Callable

import yaml

from tools.fuzz.flags import fuzz_flags
from tools.fuzz.wavs import fuzz_wavs
from tools.fuzz.minilm_dirs import fuzz_minilm_dirs
from tools.fuzz.store_rows import fuzz_store_rows
from tools.fuzz.mutations import HOSTILE_VALUES, dump_json, dump_yaml, mutate_bytes, mutate_data, mutate_text
from tools.fuzz.tally import MAX_MESSAGE, FuzzTally, judge, judge_file

SPECIAL_STORIES = [
    "a: &a [x,x,x,x,x,x,x,x,x]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a]\nc: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b]\n"
    "d: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c]\nscene: kitchen_table\nturns:\n  - user: hi\n    expect_state: *d\n",
    "scene: kitchen_table\nturns:\n  - user: " + "[" * 20000 + "]" * 20000 + "\n",
    "scene: kitchen_table\nturns:\n  - point: [" + "9" * 5000 + "]\n",
    "scene: kitchen_table\nturns:\n  - user: hi\n    after: .nan\n",
    "scene: kitchen_table\nturns:\n  - user: hi\n    after: .inf\n",
]


BUILT_IN_STORY = {
    "name": "which cup", "scene": "kitchen_table", "config": {"max_rounds": 3, "confirm": False},
    "turns": [{"point": [3, 4]}, {"user": "bring me that cup", "expect": "Which cup do you mean?"},
              {"user": "the green one", "expect_call": "carry #cup", "expect_grounded": 4,
               "expect_state": "resolved", "after": 0.5}],
}


STORIES_DIR_ENV = "DIALOG_AGENT_FUZZ_STORIES"  # a folder of stories to mutate, e.g. the checkout's


def story_seeds() -> list[Any]:
    """The stories to mutate: those in $DIALOG_AGENT_FUZZ_STORIES (the fuzz script and test set
    it to the checkout's stories/), else a built-in one, so an installed package needs no
    checkout."""
    folder = os.environ.get(STORIES_DIR_ENV)
    found = [yaml.safe_load(p.read_text(encoding="utf-8"))
             for p in sorted(Path(folder).glob("*.yaml"))] if folder else []
    return found or [BUILT_IN_STORY]


class RunCrash(Exception):
    """A story that loaded but crashed while it ran (the runner reports it as an ERROR)."""


def _control_characters(text: str) -> bool:
    return any(ord(c) < 32 and c not in "\n" or 0x7F <= ord(c) < 0xA0 for c in text)


def load_and_run_story(path: Path) -> None:
    """Load the story; run every accepted one against the real manager (a stand-in NLU,
    the attribute clarifier) and render its reports, terminal and JUnit: a crash in the run
    or a control character in a report is a failure."""
    import xml.etree.ElementTree as ET

    from dialog_agent.clarifiers import make_clarifier
    from dialog_agent.stories.junit import junit_tree
    from dialog_agent.stories.loader import load_story
    from dialog_agent.stories.report import plain_lines
    from dialog_agent.stories.results import ERROR
    from dialog_agent.stories.runner import run_story
    from tools.fuzz.chat import FuzzNLU

    result = run_story(load_story(path), FuzzNLU(), lambda kind: make_clarifier("attribute"))
    if result.status == ERROR:
        raise RunCrash(result.message()[:300])
    report = "\n".join(plain_lines([result], 100)) + ET.tostring(junit_tree([result]), encoding="unicode")
    if _control_characters(report):
        raise RunCrash(f"control characters in the report of {result.name[:80]!r}")


def fuzz_stories(count: int, seed: int = 0) -> FuzzTally:
    from dialog_agent.stories.loader import StoryError

    rng = random.Random(seed)
    seeds = story_seeds()
    tally = FuzzTally("stories")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "story.yaml"
        for n in range(count):
            roll = rng.random()
            if n < len(SPECIAL_STORIES):
                text = SPECIAL_STORIES[n]
            elif roll < 0.6:
                text = dump_yaml(rng, mutate_data(rng, rng.choice(seeds)))
            else:
                text = mutate_text(rng, dump_yaml(rng, rng.choice(seeds)), 200_000)
            judge_file(rng, tally, path, text, load_and_run_story, StoryError)
    return tally


def scene_seeds() -> list[Any]:
    from dialog_agent.scenes import demo_scene_path, list_demo_scenes

    return [json.loads(demo_scene_path(name).read_text(encoding="utf-8")) for name in list_demo_scenes()]


# what an `image` may name: files outside the folder, non-images, an image too large
HOSTILE_IMAGES = ["/etc/passwd", "../../etc/hostname", "../outside.png", "notes.txt", "big.png",
                  "sub/../two_cups.png", "sub/../../outside.png", "~/x.png", "C:\\x.png",
                  "missing.png", ".", "sub", "\x00", "a" * 900]


def _scene_folder(tmp: Path) -> Path:
    """The scene's folder: the demo scenes' PNGs, a text file, an image too large, a
    subfolder, and an image just outside."""
    from PIL import Image

    from dialog_agent.perception.scene_image import MAX_SIDE
    from dialog_agent.scenes import demo_scene_path, list_demo_scenes

    folder = tmp / "scenes"
    (folder / "sub").mkdir(parents=True)
    for name in list_demo_scenes():
        png = demo_scene_path(name).with_suffix(".png")
        if png.is_file():
            (folder / png.name).write_bytes(png.read_bytes())
    (folder / "notes.txt").write_text("no picture")
    Image.new("RGB", (MAX_SIDE + 1, 2)).save(folder / "big.png")
    Image.new("RGB", (64, 64)).save(tmp / "outside.png")
    return folder


def gentle_scene(rng: random.Random, data: dict) -> dict:
    """A scene that is likely still accepted, so drawing gets many inputs: some objects,
    boxes moved and resized (up to the edges), some pointed ids."""
    objects = [dict(o) for o in data["objects"] if rng.random() < 0.8] or data["objects"][:1]
    width, height = (640, 480) if data.get("image") else (8192, 8192)  # the demo PNGs' size
    for item in objects:
        x1, y1, x2, y2 = item["bbox"]
        x1, y1 = rng.uniform(0, x1), rng.uniform(0, y1)
        item["bbox"] = [x1, y1, rng.uniform(x2, width), rng.uniform(y2, height)]
    pointed = [o["id"] for o in objects if rng.random() < 0.3]
    return dict(data, objects=objects, pointed=pointed, pointing=bool(pointed) or rng.random() < 0.5)


def load_and_draw_scene(path: Path) -> None:
    """Load the scene and draw every accepted one as the chat does."""
    from dialog_agent.chat.picture import scene_picture, snapshot_of
    from dialog_agent.perception.scene_file import load_scene

    scene = load_scene(path)
    scene_picture(snapshot_of(scene.name, scene.image, scene.objects, scene.pointing, scene.pointed))


def fuzz_scenes(count: int, seed: int = 0) -> FuzzTally:
    from dialog_agent.perception.scene_file import SceneFileError

    rng = random.Random(seed)
    seeds = scene_seeds()
    tally = FuzzTally("scenes")
    with tempfile.TemporaryDirectory() as tmp:
        path = _scene_folder(Path(tmp)) / "scene.json"
        for n in range(count):
            data = copy.deepcopy(rng.choice(seeds))
            if rng.random() < 0.2:
                data["image"] = rng.choice(HOSTILE_IMAGES)
            elif rng.random() < 0.1:
                data.pop("image", None)  # a drawn table instead
            roll = rng.random()
            if n == 0:
                text = "[" * 100_000 + "]" * 100_000
            elif roll < 0.3:
                text = dump_json(gentle_scene(rng, data))
            elif roll < 0.7:
                text = dump_json(mutate_data(rng, data))
            else:
                text = mutate_text(rng, dump_json(data), 200_000)
            judge_file(rng, tally, path, text, load_and_draw_scene, SceneFileError)
    return tally


def fuzz_model_dirs(count: int, seed: int = 0, build_every: int = 20) -> FuzzTally:
    """config.json and model_card.json of the embedded checkpoint, mutated (weights linked).
    Every input goes through the card and config checks and the weight-shape check; one
    accepted input in `build_every` also builds the model and loads its weights (building
    is what takes the time, and it is the same code for every accepted config)."""
    from dialog_agent.nlu.t5.checkpoint import CheckpointError, load_t5, read_card, read_config
    from dialog_agent.paths import EMBEDDED_NLU_DIR

    rng = random.Random(seed)
    config = json.loads((EMBEDDED_NLU_DIR / "config.json").read_text())
    card = json.loads((EMBEDDED_NLU_DIR / "model_card.json").read_text())
    size_keys = ["d_model", "d_ff", "d_kv", "num_heads", "num_layers", "num_decoder_layers",
                 "vocab_size", "relative_attention_num_buckets", "layer_norm_epsilon"]
    tally = FuzzTally("model configs")
    with tempfile.TemporaryDirectory() as tmp:
        directory = Path(tmp)
        for name in ("model.safetensors", "spiece.model"):
            (directory / name).symlink_to(EMBEDDED_NLU_DIR / name)
        for n in range(count):
            new_config, new_card = dict(config), dict(card)
            roll = rng.random()
            if roll < 0.5:
                key = rng.choice(size_keys)
                new_config[key] = copy.deepcopy(rng.choice(HOSTILE_VALUES + [200_000, 128, 512, 3, 2001, 1999, 1e-30]))
            elif roll < 0.7:
                new_config = mutate_data(rng, config)
            elif roll < 0.85:
                new_card = mutate_data(rng, card)
            else:
                new_card["length_penalty"] = copy.deepcopy(rng.choice(HOSTILE_VALUES))
            text = dump_json(new_config)
            if rng.random() < 0.1:
                text = mutate_text(rng, text)
            (directory / "config.json").write_text(text, encoding="utf-8", errors="surrogatepass")
            (directory / "model_card.json").write_text(dump_json(new_card), encoding="utf-8")

            build = rng.randrange(build_every) == 0

            def load() -> None:
                read_card(directory)
                (load_t5 if build else read_config)(directory)

            judge(tally, load, CheckpointError, text[:300], len(str(directory)) + 40)
    return tally


def source_seeds() -> list[str]:
    """`p | labels | utterance` lines from the stories' utterances and the demo scenes' labels."""
    labels = sorted({o["label"] for s in scene_seeds() for o in s["objects"]})
    utterances = sorted({t["user"] for s in story_seeds() for t in s.get("turns", []) if "user" in t})
    rng = random.Random(0)
    lines = []
    for utterance in utterances:
        chosen = rng.sample(labels, rng.randint(0, 3))
        lines.append(f"{rng.choice(['yes', 'no'])} | {', '.join(chosen)} | {utterance}")
    return lines


def fuzz_lines(count: int, seed: int = 0) -> list[bytes]:
    rng = random.Random(seed)
    seeds = source_seeds()
    lines = []
    for _ in range(count):
        text = rng.choice(seeds)
        if rng.random() < 0.85:
            text = mutate_text(rng, text, 12_000)
        data = text.encode("utf-8", errors="surrogatepass").replace(b"\n", b" ")
        if rng.random() < 0.05:
            data = mutate_bytes(rng, data).replace(b"\n", b" ")
        lines.append(data)
    return lines


def fuzz_predict(count: int, seed: int = 0, threads: int = 1, beams: int = 4) -> FuzzTally:
    """The fuzzed lines through `dialog-agent predict` (in-process, stdin from a file): one
    output line per input line, every non-empty output a grammatical target."""
    from cli.main import main
    from dialog_agent.nlu_io import TargetGrammarError, parse_target

    lines = fuzz_lines(count, seed)
    tally = FuzzTally("predict sources", inputs=len(lines))
    with tempfile.TemporaryDirectory() as tmp:
        source, target = Path(tmp) / "in.txt", Path(tmp) / "out.txt"
        source.write_bytes(b"\n".join(lines) + b"\n")
        saved = sys.stdin, sys.stdout, sys.stderr
        start = time.perf_counter()
        with source.open("rb") as stdin, target.open("w", encoding="utf-8") as stdout:
            sys.stdin, sys.stdout, sys.stderr = stdin, stdout, io.StringIO()
            try:
                main(["predict", "--threads", str(threads), "--beams", str(beams)])
            except Exception:  # noqa: BLE001
                tally.tracebacks += 1
                tally.fail("traceback " + traceback.format_exc().strip().splitlines()[-1], "predict run")
            finally:
                errors = sys.stderr.getvalue()
                sys.stdin, sys.stdout, sys.stderr = saved
        tally.slowest_s = time.perf_counter() - start
        outputs = target.read_text(encoding="utf-8").split("\n")[:-1]
    if len(outputs) != len(lines):
        tally.misaligned += 1
        tally.fail("misaligned", f"{len(lines)} lines in, {len(outputs)} out")
    for line, output in zip(lines, outputs):
        if not output:
            tally.refused += 1
            continue
        try:
            parse_target(output)
            tally.accepted += 1
        except TargetGrammarError:
            tally.ungrammatical += 1
            tally.fail("ungrammatical", (line[:120], output))
    for message in errors.splitlines():
        if len(message) > MAX_MESSAGE:
            tally.bad_messages += 1
            tally.fail("bad message", message[:300])
    return tally


READERS: dict[str, Callable[..., FuzzTally]] = {
    "predict": fuzz_predict,
    "stories": fuzz_stories,
    "scenes": fuzz_scenes,
    "models": fuzz_model_dirs,
    "flags": fuzz_flags,
    "wavs": fuzz_wavs,
    "minilm": fuzz_minilm_dirs,
    "store": fuzz_store_rows,
}


