"""The domain language model: what people say to the robot of one domain (kitchen,
workbench, a user's own), as the NLU data generator writes it for that domain, turned into a
Kneser-Ney trigram ARPA model (ngram.py) and a dictionary cut to its words.

Why: pocketsphinx's general en-us model spreads its probability over all of English and
gets most words of a short robot request wrong; the requests our generator writes (frames,
verbs, activity nouns, the domain's labels) cover what is said to the robot. Built once (a
minute for the full corpus) and cached under the cache directory, keyed by everything it is
built from (the domain's sha256 among it, so each domain's model lives beside the others).
"""
from __future__ import annotations

import hashlib
import json
import os
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Iterable

from dialog_agent.speech.spelling import words_of  # noqa: F401  (callers import it from here)

if TYPE_CHECKING:
    from dialog_agent.domains import Domain

# Generated requests: the generator's full training size. On 80 requests generated from the
# validation narrations (seed 1, en-us+klatt) 65,716 gave 12.7% WER, 20,000 15.8%.
CORPUS_SIZE = 65_716
CORPUS_SEED = 0
FORMAT_VERSION = "7"  # bump when the corpus or the files change (3: Kneser-Ney, 4: scene slot, 6: turns, 7: compounds)
# The answer model (heard while a question is open): the same corpus with every answer line
# this many times, so the answers are about half of it instead of 3%. On 90 answers (the
# dialog's yes/no/cancel words and 60 clarifier answers; the bench's voices) heard exactly and
# surely: x1 50.0%, x10 63.3%, x25 67.8%, x60 67.8% (before the dialog words were weighted);
# with DIALOG_WORD_WEIGHT, `bench speech --answers`: 78.9% against the request model's 57.8%,
# at a cost of 1.3 points of WER on requests heard with it (docs/speech.md, fifth round).
ANSWER_WEIGHT = 25
# ... and in it each yes/no/cancel word of the dialog this many times: together about a third
# of the answers (2,300 clarifier answers, 30 words), as a confirmation question asks for them.
DIALOG_WORD_WEIGHT = 40
# The turns the dialog takes without a request (small talk, cancel words, corrections:
# answers.py), each this many times in both models: "thank you" once among 94,000 lines of
# requests was heard as "sag to". On 80 of them (`bench speech --answers`, seed 1) heard
# exactly by the request model: x3 81.2%, x10 85.0%, x30 86.2% (acted on 58.8 / 66.2 /
# 73.8%), the human-style requests' words the same at each (docs/speech.md, sixth round).
TURN_WEIGHT = 30
ARPA_FILE, DICT_FILE, META_FILE = "domain.arpa", "domain.dict", "meta.json"


@dataclass(frozen=True)
class DomainModel:
    """Where a built model lies: the ARPA language model and its pronunciation dictionary."""

    directory: Path

    @property
    def arpa(self) -> Path:
        return self.directory / ARPA_FILE

    @property
    def dictionary(self) -> Path:
        return self.directory / DICT_FILE


def cache_root() -> Path:
    """$DIALOG_AGENT_CACHE_DIR, else ~/.cache/dialog-agent."""
    return Path(os.environ.get("DIALOG_AGENT_CACHE_DIR") or Path.home() / ".cache" / "dialog-agent")


def model_paths():
    """The pocketsphinx en-us acoustic model directory and CMU dictionary file."""
    import pocketsphinx

    root = Path(pocketsphinx.get_model_path()) / "en-us"
    return root / "en-us", root / "cmudict-en-us.dict"


def read_cmu(path: Path) -> dict[str, list[str]]:
    """word -> its pronunciations (the first one first) of a CMU-format dictionary."""
    table: dict[str, list[str]] = {}
    with path.open(encoding="utf-8") as handle:
        for line in handle:
            parts = line.split()
            if len(parts) < 2:
                continue
            word = re.sub(r"\(\d+\)$", "", parts[0])
            table.setdefault(word, []).append(" ".join(parts[1:]))
    return table


def _generator_requests(size: int, seed: int, domain: "Domain") -> tuple[list[str], set[str]]:
    """Utterances of `size` training requests generated for `domain`, and the real words
    behind them (narrations, nouns): words a typo made are not among those."""
    from nlu_data.generate import generate_split

    samples = generate_split(None, "train", size, seed, domain=domain)
    utterances = [sample.source.split("|", 2)[2] for sample in samples]
    real: set[str] = set()
    for sample in samples:
        real.update(words_of(sample.narration))
        for noun in sample.nouns:
            real.update(words_of(noun))
    return utterances, real


def _language_words() -> set[str]:
    from nlu_data.language import language

    return set(words_of(str(language())))


def build_corpus(utterances: Iterable[str], cmu: dict, real_words: set[str],
                 domain: "Domain | None" = None, answer_weight: int = 1) -> list[str]:
    """One line of words per request; a request with a word that is neither in the CMU
    dictionary nor a real word (a typo of the generator's noise) is left out; requests of two
    parts made from them (compounds.py). Then the answers to the robot's questions
    (answers.py), `answer_weight` times, the small talk, cancel words and corrections
    (TURN_WEIGHT; written forms such as "thx" left out the same way), and every label of
    `domain` (default the kitchen) once, so each can be recognized. Last, the scene-slot copy
    of every line that names an object (scene_slot.py)."""
    from dialog_agent.domains import load_domain
    from dialog_agent.speech.answers import answer_lines, turn_lines
    from dialog_agent.speech.compounds import compound_lines
    from dialog_agent.speech.scene_slot import slot_lines

    def spoken(texts: Iterable[str]) -> list[str]:
        kept = (words_of(text) for text in texts)
        return [" ".join(words) for words in kept if words and all(w in cmu or w in real_words for w in words)]

    domain = load_domain(domain)
    lines = spoken(utterances)
    lines += compound_lines(lines, CORPUS_SEED, domain)
    dialog_weight = DIALOG_WORD_WEIGHT if answer_weight > 1 else 1
    lines += [" ".join(words_of(line)) for line in answer_lines(domain, dialog_weight)] * answer_weight
    lines += spoken(turn_lines(domain, TURN_WEIGHT))
    lines += [" ".join(words_of(label)) for label in domain.labels]
    return lines + slot_lines(lines, domain)


def _key(size: int, seed: int, domain: "Domain", answer_weight: int = 1) -> str:
    import pocketsphinx

    from dialog_agent.dialog.utterance_parts import WORDS_FILE as UTTERANCE_PARTS_FILE
    from dialog_agent.speech import compounds
    from nlu_data.generate import GENERATOR_VERSION
    from prompts import PROMPTS_DIR

    language_file = Path(__import__("nlu_data").__file__).parent / "language.yaml"
    digest = hashlib.sha256()
    for part in (FORMAT_VERSION, GENERATOR_VERSION, str(size), str(seed),
                 getattr(pocketsphinx, "__version__", "?")):
        digest.update(part.encode() + b"\0")
    digest.update(language_file.read_bytes())
    for words_file in (PROMPTS_DIR / "dialog.yaml", UTTERANCE_PARTS_FILE):  # answers, turns
        digest.update(words_file.read_bytes())
    digest.update(f"turns x{TURN_WEIGHT}, compounds {compounds.COMPOUND_SHARE}".encode())
    digest.update(domain.sha256.encode())
    if answer_weight != 1:  # the answer model: its own key
        digest.update(f"answers x{answer_weight}, dialog words x{DIALOG_WORD_WEIGHT}".encode())
    return digest.hexdigest()[:16]


def build(directory: Path, size: int = CORPUS_SIZE, seed: int = CORPUS_SEED,
          domain: "Domain | None" = None, answer_weight: int = 1,
          generated: tuple[list[str], set[str]] | None = None) -> DomainModel:
    """Write the ARPA model, the dictionary and meta.json of `domain` (default the kitchen)
    into `directory` (atomically); `answer_weight` > 1 makes the answer model. `generated`:
    the generator's requests for (size, seed, domain) when the caller has them already."""
    from dialog_agent.domains import load_domain
    from dialog_agent.speech.ngram import KneserNey
    from dialog_agent.speech.pronounce import pronounce
    from dialog_agent.speech.scene_slot import SLOTS

    _, cmu_file = model_paths()
    cmu = read_cmu(cmu_file)
    domain = load_domain(domain)
    utterances, real = generated or _generator_requests(size, seed, domain)
    real = real | _language_words()
    lines = build_corpus(utterances, cmu, real, domain, answer_weight)
    lm = KneserNey(lines)
    vocabulary = sorted({w for line in lines for w in line.split()} - set(SLOTS))  # per scene
    directory.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=".building-", dir=directory.parent))
    with (work / ARPA_FILE).open("w", encoding="utf-8") as handle:
        lm.write_arpa(handle)
    with (work / DICT_FILE).open("w", encoding="utf-8") as handle:
        for word in vocabulary:
            for n, phones in enumerate(cmu.get(word) or [pronounce(word)]):
                if phones:
                    handle.write(f"{word}{f'({n + 1})' if n else ''} {phones}\n")
    meta: dict = {"requests": size, "seed": seed, "lines": len(lines), "words": len(vocabulary),
                  "not_in_cmu": sorted(w for w in vocabulary if w not in cmu)}
    if domain.name != "kitchen":  # the kitchen's meta stays as it was
        meta["domain"] = {"name": domain.name, "sha256": domain.sha256}
    if answer_weight != 1:
        meta["answer_weight"] = answer_weight
    (work / META_FILE).write_text(json.dumps(meta, indent=1))
    try:
        work.rename(directory)
    except OSError:  # built meanwhile by another process: keep that one
        import shutil

        shutil.rmtree(work, ignore_errors=True)
    return DomainModel(directory)


def domain_model(size: int = CORPUS_SIZE, seed: int = CORPUS_SEED,
                 root: Path | None = None, announce=None,
                 domain: "Domain | str | Path | None" = None, answers: bool = False) -> DomainModel:
    """The cached model of `domain` (a Domain, a shipped name or a file; default the
    kitchen), built first when it is not there yet (`announce()` is called before that
    build, so a front end can say why it waits); `answers`: the answer model."""
    return _cached(size, seed, root, announce, domain, (ANSWER_WEIGHT if answers else 1,))[0]


def domain_models(size: int = CORPUS_SIZE, seed: int = CORPUS_SEED, root: Path | None = None,
                  announce=None, domain: "Domain | str | Path | None" = None) -> tuple[DomainModel, DomainModel]:
    """The request model and the answer model of `domain`, as `domain_model` gives each;
    those not cached are built from one run of the generator (`announce()` once before)."""
    requests, answers = _cached(size, seed, root, announce, domain, (1, ANSWER_WEIGHT))
    return requests, answers


def _cached(size: int, seed: int, root: Path | None, announce, domain, weights: tuple[int, ...]) -> list[DomainModel]:
    from dialog_agent.domains import load_domain

    domain = load_domain(domain)
    models = [DomainModel((root or cache_root()) / "speech" / f"lm-{_key(size, seed, domain, weight)}")
              for weight in weights]
    missing = [(model, weight) for model, weight in zip(models, weights)
               if not (model.arpa.is_file() and model.dictionary.is_file())]
    if missing:
        if announce is not None:
            announce()
        generated = _generator_requests(size, seed, domain)
        for model, weight in missing:
            build(model.directory, size, seed, domain, weight, generated)
    return models
