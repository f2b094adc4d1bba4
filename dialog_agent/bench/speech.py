"""Benchmark: speech in, end to end. Requests are spoken by espeak-ng (several voices and
speeds), noise is added at a few SNRs, the recognizer decodes them, and the NLU runs on the
transcripts next to the same requests typed.

    dialog-agent bench speech [--data FILE|PREFIX] [--domain NAME|FILE] [--limit N]
                              [--voices A,B] [--speeds S,T] [--min-confidence P]

Each request is spoken once per noise level, by one voice/speed pair (the pairs take turns
over the requests, so every pair hears a quarter of the set and the run stays short). Rows:
word error rate (edits / reference words, words as the recognizer spells them), real-time
factor (decoding seconds / audio seconds, one thread), and NLU complete match in % on the
transcripts; "typed" is the NLU on the original sources of the same requests, measured in
the same run, and the ratio is speech / typed. A request heard as nothing is not sent to
the NLU (the chat says "Sorry, I did not catch that.") and counts as a miss. The last two
columns are what the robot does with the recognizer's confidence gate (`--min-confidence`,
default that of chat and serve): "acts wrong" is a request heard surely enough to act on
that the NLU then reads wrong; "asks again" one heard as nothing or not surely enough.
`--answers` measures the answers to the robot's questions and the dialog's other turns (small
talk, corrections) instead (bench/speech_answers.py).
The default set is the domain's hand-written one (the kitchen: testsets/human_requests.jsonl,
the workbench: testsets/workbench_requests.jsonl); `--data` reads any set `eval` reads. The
recognizer hears the words of the NLU's domain: `--domain` (its model, or `--model`), else
the model's own.
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from dialog_agent.flag_ranges import BEAMS, SEED, count
from dialog_agent.bench.support import BenchError, script_main
from dialog_agent.domains.flag import add_domain_option, domain_of_flag
from dialog_agent.paths import MODEL_HELP
from dialog_agent.speech.confidence_flag import add_confidence_option
from dialog_agent.speech.defaults import MIN_CONFIDENCE
from dialog_agent.speech.gate import acted_on

TESTSETS = Path(__file__).resolve().parents[2] / "testsets"
HUMAN_REQUESTS = TESTSETS / "human_requests.jsonl"
# The hand-written requests of each shipped domain (written apart from its generator).
DOMAIN_SETS = {"kitchen": HUMAN_REQUESTS, "workbench": TESTSETS / "workbench_requests.jsonl"}
# The two voices heard best of ten on 100 requests generated from the validation
# narrations at 140 and 180 words/min (docs/speech.md): 13.2% and 13.5% WER, clean.
VOICES = ("en-us+klatt3", "en-us+klatt4")
SPEEDS = (140, 180)  # words per minute; eSpeak's default is 175
NOISE_DB = (None, 20.0, 10.0)  # SNR of white noise over the speech; None: clean


@dataclass
class Tally:
    """One row: WER counts, timing and NLU hits of the requests in one condition."""

    edits: int = 0
    words: int = 0
    audio_seconds: float = 0.0
    decode_seconds: float = 0.0
    sources: list[str] = field(default_factory=list)  # the transcripts as NLU sources
    indexes: list[int] = field(default_factory=list)  # which request each one is
    stopped: list[bool] = field(default_factory=list)  # each one the confidence gate stops (speech/gate.py)
    requests: list[int] = field(default_factory=list)  # every request of the row, heard or not


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--data", metavar="FILE|PREFIX", default=None,
                        help="requests to speak: a JSONL set or a parallel PREFIX "
                        "(.source/.target), as `eval --data` reads (default: the domain's "
                        "hand-written set, for the kitchen the human-style one)")
    add_domain_option(parser, default_help="the model's own: its words are heard, its model reads them")
    parser.add_argument("--limit", type=count(1), default=None, metavar="N", help="first N requests only")
    parser.add_argument("--voices", default=",".join(VOICES), help="espeak-ng voices (default: %(default)s)")
    parser.add_argument("--speeds", default=",".join(map(str, SPEEDS)),
                        help="words per minute (default: %(default)s)")
    parser.add_argument("--model", default=None, metavar="DIR|NAME", help=MODEL_HELP)
    parser.add_argument("--beams", type=BEAMS, default=4)
    parser.add_argument("--seed", type=SEED, default=0, help="seed of the noise")
    add_confidence_option(parser, MIN_CONFIDENCE)
    parser.add_argument("--question-open", action="store_true",
                        help="hear the requests with the answer model, as a new request is heard "
                        "while the robot's question is open")
    parser.add_argument("--answers", action="store_true",
                        help="speak the answers to the robot's questions (yes/no/cancel and clarifier "
                        "answers) and the turns the dialog takes without a request (small talk, "
                        "corrections) instead: heard by the request model and by the answer model")


def _requests(args: argparse.Namespace, domain):
    from training.data import DataError
    from training.eval_data import load_eval_set

    data = args.data or DOMAIN_SETS.get(domain.name)
    if data is None:
        raise BenchError(f"the domain {domain.name} has no hand-written set here; give --data")
    if args.data is None and not Path(data).is_file():
        raise BenchError(f"{data} is missing (a source checkout has it); give --data")
    if args.limit is not None and args.limit < 1:
        raise BenchError("--limit must be at least 1")
    try:
        return load_eval_set(data, limit=args.limit)
    except DataError as error:
        raise BenchError(str(error)) from None


def _conditions(args: argparse.Namespace) -> list[tuple[str, int]]:
    from dialog_agent.speech.errors import SpeechError, SpeechUnavailable
    from dialog_agent.speech.tts import check_voice

    voices = [v.strip() for v in args.voices.split(",") if v.strip()]
    try:
        speeds = [int(s) for s in args.speeds.split(",") if s.strip()]
    except ValueError:
        raise BenchError(f"--speeds {args.speeds}: give words per minute, e.g. 140,180") from None
    if not voices or not speeds or any(not 80 <= s <= 450 for s in speeds):
        raise BenchError("--voices and --speeds need at least one value each (speeds 80-450)")
    for voice in voices:
        try:
            check_voice(voice)
        except (SpeechError, SpeechUnavailable) as error:
            raise BenchError(str(error)) from None
    return [(voice, speed) for voice in voices for speed in speeds]


def add_noise(samples: np.ndarray, snr_db: float | None, rng: np.random.Generator) -> np.ndarray:
    """White noise at `snr_db` below the speech power (speech: samples above -50 dBFS)."""
    if snr_db is None:
        return samples
    loud = samples[np.abs(samples) > 10 ** (-50 / 20)]
    power = float(np.mean(loud.astype(np.float64) ** 2)) if len(loud) else 0.0
    noise = rng.normal(0.0, np.sqrt(power / 10 ** (snr_db / 10)), len(samples))
    return np.clip(samples + noise, -1.0, 1.0).astype(np.float32)


def _utterance(source: str) -> tuple[str, str, list[str]]:
    pointing, labels, utterance = source.split("|", 2)
    return pointing.strip(), labels.strip(), [l.strip() for l in labels.split(",") if l.strip()]


def decode_all(sources, conditions, recognizer, seed: int, answering: bool = False) -> dict[tuple, Tally]:
    """Speak, add noise, decode (`answering`: with the answer model): tallies by (noise,
    voice, speed)."""
    from dialog_agent.speech.audio import RATE, Audio
    from dialog_agent.speech.domain_lm import words_of
    from dialog_agent.speech.tts import synthesize
    from dialog_agent.speech.wer import edit_distance

    rng = np.random.default_rng(seed)
    tallies: dict[tuple, Tally] = {}
    for index, source in enumerate(sources):
        voice, speed = conditions[index % len(conditions)]
        pointing, label_text, labels = _utterance(source)
        utterance = source.split("|", 2)[2]
        recognizer.add_labels(labels)  # what the perception reports for this scene
        clean = synthesize(utterance, voice, speed, rate=RATE).samples
        reference = words_of(utterance)
        for snr in NOISE_DB:
            transcript = recognizer.transcribe(Audio(add_noise(clean, snr, rng), RATE), answering=answering)
            tally = tallies.setdefault((snr, voice, speed), Tally())
            tally.edits += edit_distance(reference, transcript.text.split())
            tally.words += len(reference)
            tally.audio_seconds += transcript.audio_seconds
            tally.decode_seconds += transcript.decode_seconds
            tally.requests.append(index)
            if transcript.heard:
                tally.sources.append(f"{pointing} | {label_text} | {transcript.text}")
                tally.indexes.append(index)
                tally.stopped.append(not acted_on(transcript.text, transcript.unsure))
        if (index + 1) % 50 == 0:
            print(f"  {index + 1}/{len(sources)} requests decoded", file=sys.stderr, flush=True)
    return tallies


def _hits(nlu, sources: list[str], references: list[str], beams: int) -> list[bool]:
    """Per source: is the NLU's reading the reference (compared in the NLU's domain: its
    verbs and replies, not the kitchen's)?"""
    from training.metrics import complete_match

    predictions = [p.text or "" for p in nlu.predict_detailed(sources, num_beams=beams)] if sources else []
    domain = getattr(nlu, "domain", None)
    return [complete_match([r], [p], domain) == 100.0 for r, p in zip(references, predictions)]


def _merge(tallies: list[Tally]) -> Tally:
    total = Tally()
    for t in tallies:
        total.edits += t.edits
        total.words += t.words
        total.audio_seconds += t.audio_seconds
        total.decode_seconds += t.decode_seconds
        total.sources += t.sources
        total.indexes += t.indexes
        total.stopped += t.stopped
        total.requests += t.requests
    return total


def report(tallies: dict[tuple, Tally], data, nlu, beams: int) -> list[str]:
    """The markdown table: one row per noise level and voice/speed, one summary per level."""
    references = list(data.references)
    typed = _hits(nlu, list(data.sources), references, beams)
    lines = ["| noise | voice | wpm | requests | WER % | RTF | NLU complete % speech | typed | ratio "
             "| acts wrong % | asks again % |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for snr in NOISE_DB:
        rows = [(key, t) for key, t in tallies.items() if key[0] == snr]
        for (_, voice, speed), tally in rows + [((snr, "all", "-"), _merge([t for _, t in rows]))]:
            hits = _hits(nlu, tally.sources, [references[i] for i in tally.indexes], beams)
            requests = len(tally.requests)
            speech = 100.0 * sum(hits) / max(requests, 1)
            wrong = 100.0 * sum(not hit and not stopped for hit, stopped in zip(hits, tally.stopped)) / max(requests, 1)
            again = 100.0 * (requests - len(tally.sources) + sum(tally.stopped)) / max(requests, 1)
            typed_pct = 100.0 * sum(typed[i] for i in tally.requests) / max(requests, 1)
            label = "clean" if snr is None else f"{snr:g} dB"
            bold = "**" if voice == "all" else ""
            lines.append(
                f"| {bold}{label}{bold} | {voice} | {speed} | {requests} | "
                f"{100.0 * tally.edits / max(tally.words, 1):.1f} | "
                f"{tally.decode_seconds / max(tally.audio_seconds, 1e-9):.3f} | {speech:.1f} | "
                f"{typed_pct:.1f} | {speech / typed_pct if typed_pct else 0:.2f} | "
                f"{wrong:.1f} | {again:.1f} |")
    return lines


def run(args: argparse.Namespace) -> int:
    import os
    import time

    from dialog_agent.nlu.loading import load_nlu
    from dialog_agent.nlu.threads import set_threads
    from dialog_agent.speech.asr import Recognizer
    from dialog_agent.speech.errors import SpeechUnavailable

    if args.answers and (args.data is not None or args.question_open):
        raise BenchError("--answers speaks the answers to the robot's questions: it takes no "
                         "--data or --question-open")
    chosen = domain_of_flag(args.domain, BenchError) if args.domain is not None else None
    conditions = _conditions(args)
    set_threads(1)
    started = time.perf_counter()
    try:  # before decoding: a model that does not fit the domain fails at once
        nlu = load_nlu(args.model, domain=chosen)
    except (OSError, ValueError) as error:
        raise BenchError(f"cannot load the NLU model: {error}") from None
    domain = nlu.domain  # --domain, else the model's own (the kitchen for the default model)
    data = None if args.answers else _requests(args, domain)
    try:
        recognizer = Recognizer(announce=lambda: print("building the speech language model...",
                                                       file=sys.stderr),
                                min_confidence=args.min_confidence, domain=domain)
    except SpeechUnavailable as error:
        raise BenchError(str(error)) from None
    if args.answers:
        from dialog_agent.bench.speech_answers import answer_table

        print(f"speech benchmark ({domain.name}): the answers to the robot's questions, clean, voices "
              f"{', '.join(sorted({v for v, _ in conditions}))}, speeds "
              f"{', '.join(sorted({str(s) for _, s in conditions}))} wpm")
        print("\n".join(answer_table(recognizer, domain, conditions, args.seed, args.limit)))
        print(f"{time.perf_counter() - started:.0f} s in all")
        return 0
    tallies = decode_all(data.sources, conditions, recognizer, args.seed, args.question_open)
    lines = report(tallies, data, nlu, args.beams)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"speech benchmark ({domain.name}): {len(data.sources)} requests of {data.origin}, "
          f"voices {', '.join(sorted({v for v, _ in conditions}))}, "
          f"speeds {', '.join(sorted({str(s) for _, s in conditions}))} wpm, beams {args.beams}"
          + (", heard as while a question is open (the answer model)" if args.question_open else ""))
    print("\n".join(lines))
    print(f"{time.perf_counter() - started:.0f} s in all; load average (1 min) {load:.2f} "
          f"on {os.cpu_count()} CPUs")
    return 0


def main(argv: list[str] | None = None) -> int:
    return script_main("bench_speech.py", __doc__.splitlines()[0], add_arguments, run, argv)


if __name__ == "__main__":
    sys.exit(main())
