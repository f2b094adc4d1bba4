"""Seeded fuzzing of the readers: predict sources, stories, scenes and model directories.

Each reader gets inputs made from real seeds (the stories, the demo scenes, the embedded
checkpoint's config) by random mutations: hostile characters, spans deleted or repeated,
values swapped for hostile ones (nan, huge numbers, deep nesting, wrong types), YAML aliases,
other encodings. A reader passes when every input is either accepted or refused with its own
one-line error, never a traceback; predict must also keep one output line per input line and
write only grammatical targets. The test suite runs a few hundred inputs; the script
`scripts/fuzz_readers.py` runs ten thousand per reader and prints the table.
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
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import yaml

MAX_MESSAGE = 600  # an error line longer than this (beyond its path) counts as a bad message

SPICE = [
    "#", "##", "|", ",", "{X}", "{}", "[/]", "\x00", "\ufeff", "\u200b", "\u202e", "\t", "\r",
    "\x1b[31m", "\x7f", "\u0085", "\u2028", "é", "²", "İ", "ſ", "\U0001f600", "'", '"', "\\",
    "%s", "*a", "&a ", "- ", ": ", "?", "!", ";", "--", "9" * 40, "-1", ".nan", ".inf", "1e999",
    "null", "~", "yes", "no", "none", " " * 8, "\n", "carry #cup", "cup", "the", "that",
]

HOSTILE_VALUES: list[Any] = [
    None, True, False, 0, -1, 1.5, 2**31, 10**40, float("nan"), float("inf"), -float("inf"), 1e308,
    "", " ", "none", "#cup", "x" * 5000, "\x00", "é²", "[/]", [], {}, [1] * 200, [[[[[[1]]]]]],
    {"a": 1}, ["cup"], "carry #cup", "Which cup do you mean?", 3, "3",
]


@dataclass
class FuzzTally:
    """What one reader did with its inputs."""

    reader: str
    inputs: int = 0
    accepted: int = 0
    refused: int = 0
    tracebacks: int = 0
    ungrammatical: int = 0
    misaligned: int = 0
    bad_messages: int = 0
    slowest_s: float = 0.0
    examples: list[str] = field(default_factory=list)  # the first few failures, for the report

    def fail(self, what: str, sample: Any) -> None:
        if len(self.examples) < 5:
            self.examples.append(f"{what}: {repr(sample)[:200]}")

    @property
    def clean(self) -> bool:
        return not (self.tracebacks or self.ungrammatical or self.misaligned or self.bad_messages)


# ---------------------------------------------------------------- mutations

def mutate_text(rng: random.Random, text: str, max_chars: int = 20_000) -> str:
    """One to four random edits of `text` (bounded length)."""
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(8)
        n = len(text)
        i = rng.randint(0, n)
        j = rng.randint(i, min(n, i + 40))
        if op == 0:
            text = text[:i] + rng.choice(SPICE) + text[i:]
        elif op == 1:
            text = text[:i] + text[j:]
        elif op == 2:
            text = text[:i] + text[i:j] * rng.randint(2, 50) + text[j:]
        elif op == 3:
            text = text[:i] + "".join(chr(rng.randrange(0x20, 0x3000)) for _ in range(rng.randint(1, 5))) + text[i:]
        elif op == 4:
            text = text[:i]
        elif op == 5:
            text = text.upper() if rng.random() < 0.5 else text.swapcase()
        elif op == 6:
            text = text[:i] + chr(rng.randrange(0, 0x20)) + text[i:]
        else:
            text = text[:i] + rng.choice(SPICE) * rng.randint(1, 3000) + text[j:]
        text = text[:max_chars]
    return text


def mutate_bytes(rng: random.Random, data: bytes) -> bytes:
    """An encoding-level change: UTF-16, Latin-1, a BOM, or a few random bytes."""
    op = rng.randrange(5)
    text = data.decode("utf-8", errors="replace")
    if op == 0:
        return text.encode(rng.choice(["utf-16", "utf-16-le", "utf-32"]))
    if op == 1:
        return text.encode("latin-1", errors="replace")
    if op == 2:
        return b"\xef\xbb\xbf" + data
    data = bytearray(data)
    for _ in range(rng.randint(1, 5)):
        if data:
            data[rng.randrange(len(data))] = rng.randrange(256)
    return bytes(data)


def _paths(data: Any, max_depth: int = 12) -> list[tuple]:
    """Every place in `data` (as key paths), not descending below `max_depth`."""
    found: list[tuple] = []
    stack: list[tuple[tuple, Any]] = [((), data)]
    while stack:
        prefix, value = stack.pop()
        found.append(prefix)
        if len(prefix) >= max_depth:
            continue
        if isinstance(value, dict):
            stack.extend((prefix + (key,), child) for key, child in value.items())
        elif isinstance(value, list):
            stack.extend((prefix + (index,), child) for index, child in enumerate(value[:50]))
    found.sort(key=repr)  # a stable order for a given seed
    return found


def _deep(depth: int) -> Any:
    value: Any = 1
    for _ in range(depth):
        value = [value]
    return value


def mutate_data(rng: random.Random, data: Any) -> Any:
    """One to three structural edits: a value replaced by a hostile one, a key removed or
    added, a list cut or repeated, a subtree shared (an alias once dumped as YAML)."""
    data = copy.deepcopy(data)
    for _ in range(rng.randint(1, 3)):
        paths = _paths(data)
        path = rng.choice(paths)
        if not path:
            if rng.random() < 0.1:
                data = rng.choice(HOSTILE_VALUES)
            continue
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        key = path[-1]
        op = rng.randrange(7)
        if op <= 2:
            if rng.random() < 0.1:
                parent[key] = _deep(rng.choice([40, 200]))
            else:
                parent[key] = copy.deepcopy(rng.choice(HOSTILE_VALUES))
        elif op == 3 and isinstance(parent, dict):
            del parent[key]
        elif op == 3 and isinstance(parent, list):
            del parent[key]
        elif op == 4 and isinstance(parent, dict):
            parent[rng.choice(["extra", "lable", "turn", 1, "expect_cal", "pointing"])] = copy.deepcopy(
                rng.choice(HOSTILE_VALUES))
        elif op == 5 and isinstance(parent[key], list) and parent[key]:
            parent[key] = parent[key] * rng.randint(2, 300)
        else:
            other = rng.choice(paths)
            if other[: len(path)] == path or path[: len(other)] == other:
                continue  # sharing an ancestor or a descendant would make a cycle
            source = data
            for part in other:
                source = source[part]
            parent[key] = source  # shared: YAML writes an anchor and an alias
    return data


def _dump_yaml(rng: random.Random, data: Any) -> str:
    try:
        return yaml.safe_dump(data, allow_unicode=rng.random() < 0.5, sort_keys=False,
                              default_flow_style=rng.choice([None, True, False]))
    except (yaml.YAMLError, RecursionError, ValueError):
        return "scene: kitchen_table\nturns: [{user: hi}]\n"


def _dump_json(data: Any) -> str:
    try:
        return json.dumps(data)
    except (ValueError, RecursionError, TypeError):
        return "{}"


SPECIAL_STORIES = [
    "a: &a [x,x,x,x,x,x,x,x,x]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a]\nc: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b]\n"
    "d: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c]\nscene: kitchen_table\nturns:\n  - user: hi\n    expect_state: *d\n",
    "scene: kitchen_table\nturns:\n  - user: " + "[" * 20000 + "]" * 20000 + "\n",
    "scene: kitchen_table\nturns:\n  - point: [" + "9" * 5000 + "]\n",
    "scene: kitchen_table\nturns:\n  - user: hi\n    after: .nan\n",
    "scene: kitchen_table\nturns:\n  - user: hi\n    after: .inf\n",
]


# ---------------------------------------------------------------- readers

def _judge(tally: FuzzTally, run: Callable[[], Any], expected: type[Exception], sample: Any,
           limit: int) -> None:
    """Run one input: accepted, refused with a good one-line message, or a failure."""
    tally.inputs += 1
    start = time.perf_counter()
    try:
        run()
        tally.accepted += 1
    except expected as error:
        tally.refused += 1
        message = str(error)
        if "\n" in message or len(message) > limit + MAX_MESSAGE or not message.strip():
            tally.bad_messages += 1
            tally.fail("bad message", message[:300])
    except Exception:  # noqa: BLE001 (a fuzzer counts what it is looking for)
        tally.tracebacks += 1
        tally.fail("traceback " + traceback.format_exc().strip().splitlines()[-1], sample)
    tally.slowest_s = max(tally.slowest_s, time.perf_counter() - start)


BUILT_IN_STORY = {
    "name": "which cup", "scene": "kitchen_table", "config": {"max_rounds": 3, "confirm": False},
    "turns": [{"point": [3, 4]}, {"user": "bring me that cup", "expect": "Which cup do you mean?"},
              {"user": "the green one", "expect_call": "carry #cup", "expect_grounded": 4,
               "expect_state": "resolved", "after": 0.5}],
}


STORIES_DIR_ENV = "DIALOG_AGENT_FUZZ_STORIES"  # a folder of stories to mutate, e.g. the checkout's


def _judge_file(rng: random.Random, tally: FuzzTally, path: Path, text: str,
                load: Callable[[Path], Any], expected: type[Exception]) -> None:
    """Write `text` to `path` (its bytes mangled one time in ten: the readers get raw
    bytes) and judge what `load(path)` does with it."""
    data = text.encode("utf-8", errors="surrogatepass")
    if rng.random() < 0.1:
        data = mutate_bytes(rng, data)
    path.write_bytes(data)
    _judge(tally, lambda: load(path), expected, text[:300], len(str(path)))


def story_seeds() -> list[Any]:
    """The stories to mutate: those in $DIALOG_AGENT_FUZZ_STORIES (the fuzz script and test set
    it to the checkout's stories/), else a built-in one, so an installed package needs no
    checkout."""
    folder = os.environ.get(STORIES_DIR_ENV)
    found = [yaml.safe_load(p.read_text(encoding="utf-8"))
             for p in sorted(Path(folder).glob("*.yaml"))] if folder else []
    return found or [BUILT_IN_STORY]


def fuzz_stories(count: int, seed: int = 0) -> FuzzTally:
    from dialog_agent.stories.loader import StoryError, load_story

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
                text = _dump_yaml(rng, mutate_data(rng, rng.choice(seeds)))
            else:
                text = mutate_text(rng, _dump_yaml(rng, rng.choice(seeds)), 200_000)
            _judge_file(rng, tally, path, text, load_story, StoryError)
    return tally


def scene_seeds() -> list[Any]:
    from dialog_agent.scenes import demo_scene_path, list_demo_scenes

    return [json.loads(demo_scene_path(name).read_text(encoding="utf-8")) for name in list_demo_scenes()]


def fuzz_scenes(count: int, seed: int = 0) -> FuzzTally:
    from dialog_agent.perception.scene_file import SceneFileError, load_scene

    rng = random.Random(seed)
    seeds = [dict(s, image=None) for s in scene_seeds()]  # no image file beside the copy
    tally = FuzzTally("scenes")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scene.json"
        for n in range(count):
            if n == 0:
                text = "[" * 100_000 + "]" * 100_000
            elif rng.random() < 0.6:
                text = _dump_json(mutate_data(rng, rng.choice(seeds)))
            else:
                text = mutate_text(rng, _dump_json(rng.choice(seeds)), 200_000)
            _judge_file(rng, tally, path, text, load_scene, SceneFileError)
    return tally


def fuzz_model_dirs(count: int, seed: int = 0, build_every: int = 20) -> FuzzTally:
    """config.json and model_card.json of the embedded checkpoint, mutated (weights linked).
    Every input goes through the card and config checks and the weight-shape check; one
    accepted input in `build_every` also builds the model and loads its weights (building
    is what takes the time, and it is the same code for every accepted config)."""
    from dialog_agent.nlu.checkpoint import CheckpointError, load_t5, read_card, read_config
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
            text = _dump_json(new_config)
            if rng.random() < 0.1:
                text = mutate_text(rng, text)
            (directory / "config.json").write_text(text, encoding="utf-8", errors="surrogatepass")
            (directory / "model_card.json").write_text(_dump_json(new_card), encoding="utf-8")

            build = rng.randrange(build_every) == 0

            def load() -> None:
                read_card(directory)
                (load_t5 if build else read_config)(directory)

            _judge(tally, load, CheckpointError, text[:300], len(str(directory)) + 40)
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


def _mutate_wav(rng: random.Random, data: bytes) -> bytes:
    """A header field, a chunk size or a few bytes changed, or the file cut short."""
    data = bytearray(data)
    op = rng.randrange(4)
    if op == 0:  # a field of the fmt chunk (tag, channels, rate, bits) or a chunk size
        offset = rng.choice([4, 16, 20, 22, 24, 34, 40])
        data[offset:offset + 2] = rng.randrange(65536).to_bytes(2, "little")
    elif op == 1:
        del data[rng.randrange(len(data)):]
    else:
        for _ in range(rng.randint(1, 8)):
            data[rng.randrange(min(len(data), 64))] = rng.randrange(256)
    return bytes(data)


def fuzz_wavs(count: int, seed: int = 0) -> FuzzTally:
    """The WAV reader of `transcribe` and `chat --audio` (dialog_agent/speech/audio.py)."""
    import numpy as np

    from dialog_agent.speech.audio import Audio, encode_wav, read_wav
    from dialog_agent.speech.errors import SpeechError

    rng = random.Random(seed)
    tone = np.sin(np.arange(4000) / 7.0).astype(np.float32) * 0.5
    seeds = [encode_wav(Audio(tone, rate)) for rate in (8000, 16000, 44100)]
    tally = FuzzTally("wavs")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "audio.wav"
        for _ in range(count):
            data = _mutate_wav(rng, rng.choice(seeds))
            path.write_bytes(data)
            _judge(tally, lambda: read_wav(path), SpeechError, data[:44].hex(), len(str(path)))
    return tally


READERS: dict[str, Callable[..., FuzzTally]] = {
    "predict": fuzz_predict,
    "stories": fuzz_stories,
    "scenes": fuzz_scenes,
    "models": fuzz_model_dirs,
    "wavs": fuzz_wavs,
}


def table(tallies: list[FuzzTally]) -> str:
    """The results as a plain text table."""
    head = ("reader", "inputs", "accepted", "refused", "tracebacks", "ungrammatical",
            "misaligned", "bad messages", "slowest s")
    rows = [head] + [
        (t.reader, str(t.inputs), str(t.accepted), str(t.refused), str(t.tracebacks),
         str(t.ungrammatical), str(t.misaligned), str(t.bad_messages), f"{t.slowest_s:.2f}")
        for t in tallies
    ]
    widths = [max(len(row[i]) for row in rows) for i in range(len(head))]
    return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(row, widths)) for row in rows)


__all__ = ["FuzzTally", "READERS", "fuzz_lines", "fuzz_model_dirs", "fuzz_predict", "fuzz_scenes",
           "fuzz_stories", "fuzz_wavs", "mutate_bytes", "mutate_data", "mutate_text", "table"]
