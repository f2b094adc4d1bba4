"""The NLU dataset generator: determinism, shares, consistency with DESIGN §3, no conflicts."""
import json
from collections import Counter
from pathlib import Path

import pytest

from cli.main import main
from dialog_agent.decision import decide
from dialog_agent.lexicon import resolve_hint
from dialog_agent.nlu_io import parse_meaning, parse_source, parse_target
from nlu_data.records import CATEGORIES, RESPONSE_KEYS
from nlu_data.narrations import read_narrations
from nlu_data.generate import PUBLISHED_TRAIN, category_quotas, generate_split
from dialog_agent.paths import epic_dir

SIZE, VAL_SIZE = 1400, 140


@pytest.fixture(scope="module")
def dataset(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("data") / "nlu"
    assert main(["data", "generate", "--out", str(out), "--seed", "3", "--size", str(SIZE),
                 "--val-size", str(VAL_SIZE), "--no-hf"]) == 0
    return out


def rows(directory: Path, split: str) -> list[dict]:
    return [json.loads(line) for line in (directory / f"{split}.jsonl").read_text().splitlines()]


def test_same_seed_same_bytes_other_seed_other_data(dataset, tmp_path):
    again, other = tmp_path / "again", tmp_path / "other"
    args = ["--size", str(SIZE), "--val-size", str(VAL_SIZE), "--no-hf"]
    assert main(["data", "generate", "--out", str(again), "--seed", "3", *args]) == 0
    assert main(["data", "generate", "--out", str(other), "--seed", "4", *args]) == 0
    for name in ("train.jsonl", "validation.jsonl", "meta.json"):
        assert (again / name).read_bytes() == (dataset / name).read_bytes()
    assert (other / "train.jsonl").read_bytes() != (dataset / "train.jsonl").read_bytes()


def test_category_shares_follow_the_published_set(dataset):
    counts = Counter(row["category"] for row in rows(dataset, "train"))
    assert sum(counts.values()) == SIZE
    for category, published in PUBLISHED_TRAIN.items():
        share = published / sum(PUBLISHED_TRAIN.values())
        assert abs(counts[category] / SIZE - share) < 0.002, category


def test_default_size_has_every_response_a_thousand_times():
    quotas = category_quotas(65716)
    assert quotas == PUBLISHED_TRAIN
    assert quotas["clarification"] // len(RESPONSE_KEYS) >= 1000


def test_all_seven_responses_in_both_splits(dataset):
    for split in ("train", "validation"):
        templates = Counter(row["template"] for row in rows(dataset, split))
        assert all(templates[key] > 0 for key in RESPONSE_KEYS), (split, templates)


def test_every_target_parses_and_is_what_decide_says(dataset):
    for split in ("train", "validation"):
        for row in rows(dataset, split):
            source = parse_source(row["source"])
            meaning = parse_meaning(row["meaning"])
            target = parse_target(row["target"])
            assert decide(source.pointing, source.labels, meaning, resolve_hint).text == row["target"]
            assert row["category"] in CATEGORIES
            if row["category"] == "clarification":
                assert target.key == row["template"]
            else:
                assert row["template"] is None
                assert ("#" in row["target"]) == row["category"].endswith("_point")
                assert len(target.args) == (1 if "_one_" in row["category"] else 2)
            if not source.pointing:
                assert "#" not in row["meaning"]


def test_no_identical_source_with_two_meanings(dataset):
    seen: dict[tuple, str] = {}
    for split in ("train", "validation"):
        for row in rows(dataset, split):
            s = parse_source(row["source"])
            key = (s.pointing, s.labels, s.utterance.lower().rstrip(".?!"))
            assert seen.setdefault(key, row["meaning"]) == row["meaning"], row["source"]


def test_pointed_slot_is_marked_in_the_words(dataset):
    """A `#` slot must be inferable: a hint noun said in the utterance, or a generic word."""
    for row in rows(dataset, "train"):
        meaning = parse_meaning(row["meaning"])
        slot = meaning.grounded_index
        if slot is None:
            continue
        hint = meaning.args[slot][1:]
        utterance = parse_source(row["source"]).utterance.lower()
        if hint:
            assert hint in utterance, row


def test_splits_come_from_their_own_narration_files(dataset):
    epic = epic_dir()
    for split, name in (("train", "train_narrations.csv"), ("validation", "validation_narrations.csv")):
        by_line = {n.line: n.text for n in read_narrations(epic / name)}
        for row in rows(dataset, split):
            assert by_line[row["narration_line"]] == row["narration"], (split, row)


def test_sources_vary_like_real_producers(dataset):
    train = rows(dataset, "train")
    sources = [row["source"] for row in train]
    assert sum(s.startswith(("yes | ", "no | ")) for s in sources) > 0.8 * len(sources)
    assert any(", |" in s for s in sources)  # trailing comma after the last label
    utterances = [parse_source(s).utterance for s in sources]
    assert any(u[0].isupper() for u in utterances) and any(u[0].islower() for u in utterances)
    assert any(u.endswith("?") for u in utterances) and any(u[-1].isalpha() for u in utterances)
    assert len({row["frame"] for row in train}) >= 40
    assert len({row["verb"] for row in train}) >= 40


def test_delivery_deictics_categories_and_hints_are_covered(dataset):
    train = rows(dataset, "train")
    utterances = " ".join(parse_source(r["source"]).utterance.lower() for r in train)
    for phrase in ("give me", "bring me", "hand me", "could you", "please", "that thing", "this one"):
        assert phrase in utterances, phrase
    assert any(r["meaning"].startswith("carry #") for r in train)
    two_point_slots = Counter(parse_meaning(r["meaning"]).grounded_index for r in train
                              if r["category"] == "api_two_point")
    assert two_point_slots[0] > 0 and two_point_slots[1] > 0
    # a hint that is not a COCO label still grounds onto its COCO class ("mug" -> cup)
    assert any(r["category"] == "api_one_point" and r["hint"] and r["hint"] not in r["target"]
               for r in train)


def test_generate_split_is_usable_as_a_library():
    samples = generate_split(epic_dir(), "validation", 70, seed=1)
    assert len(samples) == 70 and all(s.source and s.target for s in samples)


def test_rooms_and_people_are_destinations_never_pointed_at():
    """"bring this to the kitchen": the room (or person) is the second argument, bare, and
    the `#` always lands on the object, because the camera cannot see the kitchen."""
    from nlu_data.language import language

    lang = language()
    places = set(lang["destination_rooms"]) | set(lang["destination_people"])
    samples = [s.as_dict() for s in generate_split(epic_dir(), "train", 3000, seed=5)]
    sent = [s for s in samples if len(parse_meaning(s["meaning"]).args) == 2
            and parse_meaning(s["meaning"]).args[1] in places]
    assert len(sent) >= 40
    assert {parse_meaning(s["meaning"]).verb for s in sent} == {"carry", "put", "move"}
    for s in sent:
        assert parse_meaning(s["meaning"]).grounded_index in (None, 0), s
        assert parse_meaning(s["meaning"]).args[1] in parse_source(s["source"]).utterance.lower(), s
    assert any(parse_meaning(s["meaning"]).grounded_index == 0 for s in sent)


def test_get_or_grab_it_for_me_is_always_a_delivery():
    """"get the cup for me" and "get me the cup" mean the same: never `take` for one, `carry`
    for the other (the model cannot learn a coin flip)."""
    import re

    samples = [s.as_dict() for s in generate_split(epic_dir(), "train", 6000, seed=2)]
    asked = [s for s in samples if re.search(r"\b(get|grab)\b.*\bfor me\b", parse_source(s["source"]).utterance.lower())
             and not re.search(r"\b(out|off|from)\b", parse_source(s["source"]).utterance.lower())
             and "{x}" not in s["surface_verb"]]  # "get this open for me" is `open`
    assert len(asked) >= 20
    assert all(s["verb"] == "carry" for s in asked), [s["source"] for s in asked if s["verb"] != "carry"][:5]


def test_verb_balance_gives_rare_verb_classes_more_samples_and_one_keeps_the_old_draws():
    """EPIC narrates "take" and "put" far more often than "peel" or "water": a lower
    --verb-balance moves samples from the frequent classes to the rare ones; 1.0 is the
    narration frequency, draw for draw."""
    def verbs(samples):
        return Counter(s.meaning.split(" ")[0] for s in samples if not s.meaning.startswith("carry"))

    natural = generate_split(epic_dir(), "train", 1500, seed=2)
    assert [s.source for s in generate_split(epic_dir(), "train", 1500, seed=2, verb_balance=1.0)] == \
        [s.source for s in natural]
    flat = generate_split(epic_dir(), "train", 1500, seed=2, verb_balance=0.3)
    frequent = ("put", "take", "insert")
    share = lambda counts: sum(counts[v] for v in frequent) / sum(counts.values())  # noqa: E731
    assert share(verbs(flat)) < 0.75 * share(verbs(natural))
    assert len(verbs(flat)) > len(verbs(natural))  # more verb classes show up at all
    with pytest.raises(ValueError, match="verb balance"):
        generate_split(epic_dir(), "train", 10, seed=2, verb_balance=1.5)


def test_the_knobs_in_language_yaml_steer_the_generator(monkeypatch):
    """A probability is read from `knobs:` in language.yaml, not from the code: setting the
    share of speech-like (lower case, no comma) utterances to 1 makes every one so."""
    from dialog_agent.nlu_io import parse_source
    from dialog_agent.paths import epic_dir
    from nlu_data.generate import generate_split
    from nlu_data.language import knobs

    monkeypatch.setitem(knobs("surface"), "lower_case_below", 1.0)
    monkeypatch.setitem(knobs("capabilities"), "casing", 0.0)
    utterances = [parse_source(s.source).utterance for s in generate_split(epic_dir(), "validation", 200, seed=1)]
    assert all(u == u.lower() and "," not in u for u in utterances)
