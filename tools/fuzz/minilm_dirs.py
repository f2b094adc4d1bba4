"""Seeded fuzzing of the default model's directory (`--model DIR`, MiniLM kind).

Made from the embedded MiniLM directory: config.json and model_card.json values swapped for
hostile ones or mutated as trees and as text, decoder weights with bytes overwritten, cut
short or grown (with the card's sha256 updated half the time, so the safetensors and shape
checks are reached too), and files replaced by special ones (a link to /dev/zero or
/dev/urandom, a FIFO, a folder, a dangling link). Every input goes through all the checks
(`read_checked`); about one accepted input in `build_every` also builds the NLU on the real
encoder and predicts, and its outputs must be grammatical.
"""
from __future__ import annotations

import copy
import hashlib
import json
import random
import tempfile
from pathlib import Path

from tools.fuzz.mutations import HOSTILE_VALUES, dump_json, make_special, mutate_data, mutate_text
from tools.fuzz.tally import FuzzTally, judge

FILES = ("config.json", "model_card.json", "decoder.safetensors")
CONFIG_VALUES = HOSTILE_VALUES + [0, 3, 5, 7, 100_000, 384, 768, 1 << 20, -768, "256", 256.0, 1e-9,
                                  ["carry"] * 97, ["open", "open"], ["carry", "Open"], ["carry", 3]]
CARD_VALUES = HOSTILE_VALUES + [[], [7], [3, 3], [-8], [0], [6], [3, 6, 99], ["3"], 3, "3,6",
                                -11.0, 10.0, {"weights_sha256": "0" * 64}, {"weights_sha256": 5}]
CARD_KEYS = ("encoder_layers", "length_penalty", "fit_margin", "mend_phrases", "kind", "decoder",
             "model_input", "target_field", "decoding")
SPECIAL_FILES = ("/dev/zero", "/dev/urandom", "/dev/null", "fifo", "folder", "dangling", "loop")
PROBES = ["no |  | open the fridge", "yes | cup, bowl | wash that", "no | knife | put the knife in the sink"]


def _reset(directory: Path, originals: dict[str, bytes]) -> None:
    for name, data in originals.items():
        path = directory / name
        if path.is_symlink() or path.exists():
            if path.is_dir() and not path.is_symlink():
                path.rmdir()
            elif path.is_symlink() or not path.is_file() or path.read_bytes() != data:
                path.unlink()
        if not path.exists():
            path.write_bytes(data)


def _weights(rng: random.Random, data: bytes) -> bytes:
    """Decoder weights damaged: a tail overwritten, cut, grown, a header byte or a few bytes changed."""
    roll = rng.randrange(5)
    if roll == 0:
        return data[: len(data) - rng.randint(1, 4096)] + bytes(rng.randint(1, 4096))
    if roll == 1:
        return data[: rng.randrange(len(data))]
    if roll == 2:
        return data + bytes(rng.randint(1, 100))
    changed = bytearray(data)
    span = 200 if roll == 3 else len(changed)  # the JSON header, or anywhere
    for _ in range(rng.randint(1, 8)):
        changed[rng.randrange(span)] = rng.randrange(256)
    return bytes(changed)


def _mutate(rng: random.Random, directory: Path, config: dict, card: dict, weights: bytes) -> str:
    """Write one mutated directory; returns a short description of the input."""
    roll = rng.random()
    new_config, new_card = copy.deepcopy(config), copy.deepcopy(card)
    what = ""
    if roll < 0.25:
        key = rng.choice(sorted(config))
        new_config[key] = copy.deepcopy(rng.choice(CONFIG_VALUES))
        what = f"config {key}={str(new_config[key])[:60]}"
    elif roll < 0.4:
        new_config = mutate_data(rng, config)
        what = "config tree"
    elif roll < 0.6:
        key = rng.choice(CARD_KEYS)
        new_card[key] = copy.deepcopy(rng.choice(CARD_VALUES))
        what = f"card {key}={str(new_card[key])[:60]}"
    elif roll < 0.7:
        new_card = mutate_data(rng, card)
        what = "card tree"
    elif roll < 0.85:
        damaged = _weights(rng, weights)
        if rng.random() < 0.5:  # the card agrees: the safetensors and shape checks must refuse it
            new_card["decoder"] = {"weights_sha256": hashlib.sha256(damaged).hexdigest()}
        (directory / "decoder.safetensors").write_bytes(damaged)
        what = "weights"
    config_text, card_text = dump_json(new_config), dump_json(new_card)
    if 0.85 <= roll < 0.93:
        if rng.random() < 0.5:
            config_text = mutate_text(rng, config_text, 100_000)
        else:
            card_text = mutate_text(rng, card_text, 100_000)
        what = "json text"
    (directory / "config.json").write_text(config_text, encoding="utf-8", errors="surrogatepass")
    (directory / "model_card.json").write_text(card_text, encoding="utf-8", errors="surrogatepass")
    if roll >= 0.93:
        name, kind = rng.choice(FILES), rng.choice(SPECIAL_FILES)
        make_special(directory / name, kind)
        what = f"{name} is {kind}"
    return what


def _build_and_predict(directory: Path, encoder) -> None:  # noqa: ANN001 (a MiniLmEncoder)
    from dialog_agent.nlu.minilm.files import load_minilm_nlu
    from dialog_agent.nlu_io import parse_target

    from dialog_agent.nlu.minilm.encoder import MiniLmEncoder

    layers = json.loads((directory / "model_card.json").read_text(encoding="utf-8"))["encoder_layers"]
    encoder = MiniLmEncoder(encoder.bert, encoder.tokenizer, tuple(layers))  # as the card asks
    nlu = load_minilm_nlu(directory, encoder=encoder)
    for output in nlu.predict(PROBES):
        if output:
            parse_target(output)  # TargetGrammarError: not a refusal, a failure


def fuzz_minilm_dirs(count: int, seed: int = 0, build_every: int = 25) -> FuzzTally:
    """The embedded MiniLM directory, mutated (see the module doc)."""
    from dialog_agent.nlu.errors import CheckpointError
    from dialog_agent.nlu.minilm.encoder import MiniLmEncoder
    from dialog_agent.nlu.minilm.files import read_checked
    from dialog_agent.nlu.threads import set_threads
    from dialog_agent.paths import nlu_model_dir

    set_threads(1)
    rng = random.Random(seed)
    source = nlu_model_dir("minilm")
    originals = {name: (source / name).read_bytes() for name in FILES}
    config, card = json.loads(originals["config.json"]), json.loads(originals["model_card.json"])
    encoder = None
    due = [False]  # a build is due: set every `build_every` inputs, done at the next accepted one
    tally = FuzzTally("minilm dirs")
    with tempfile.TemporaryDirectory() as tmp:
        directory = Path(tmp) / "model"
        directory.mkdir()
        for n in range(count):
            _reset(directory, originals)
            what = _mutate(rng, directory, config, card, originals["decoder.safetensors"])
            due[0] = due[0] or n % build_every == 0

            def load() -> None:
                nonlocal encoder
                read_checked(directory)
                if due[0]:
                    due[0] = False
                    if encoder is None:
                        encoder = MiniLmEncoder.from_files(layers=tuple(card["encoder_layers"]))
                    _build_and_predict(directory, encoder)

            judge(tally, load, CheckpointError, what, len(str(directory)) + 40)
    return tally
