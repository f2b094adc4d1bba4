"""Generator breadth: everyday verbs and phrasal verbs, pronoun containers and instruments,
adjuncts, reasons and two-sentence requests, typing noise. Each keeps the meaning right:
the meaning is what the model learns, and `decide` turns it into the target."""
from __future__ import annotations

import random
import re
from collections import Counter

import pytest

from dialog_agent.decision import decide
from dialog_agent.lexicon import resolve_hint
from dialog_agent.nlu_io import parse_meaning, parse_source
from dialog_agent.paths import epic_dir
from nlu_data.records import CAPABILITIES, Task, Thing
from nlu_data.generate import generate_split
from nlu_data.language import language
from nlu_data.noise import random_capitals, typo
from nlu_data.phrases import PRONOUNS, VerbForm, one_entity_clause, verb_lexicon
from nlu_data.wording import Wording


@pytest.fixture(scope="module")
def samples() -> list[dict]:
    return [s.as_dict() for s in generate_split(epic_dir(), "train", 5000, seed=5)]


def _utterance(sample: dict) -> str:
    return " ".join(parse_source(sample["source"]).utterance.lower().split())


def _with(samples, capability):
    return [s for s in samples if capability in s["capabilities"]]


def _words(text: str) -> list[str]:
    return re.findall(r"[a-z0-9']+", text.lower())


def _is_span(phrase: str, utterance: str) -> bool:
    words, want = _words(utterance), _words(phrase)
    return any(words[i:i + len(want)] == want for i in range(len(words) - len(want) + 1))


def test_every_capability_is_used_and_meanings_stay_decidable(samples):
    shares = Counter(c for s in samples for c in s["capabilities"])
    off = {c for c in CAPABILITIES if language()["knobs"]["capabilities"].get(c) == 0.0}
    assert off <= {"noun_typo"}  # slices only so far (not in the default model's data)
    for capability in set(CAPABILITIES) - off:
        assert shares[capability] > 0, capability
    assert 0.1 < shares["verb_lexicon"] / len(samples) < 0.3
    for s in samples:
        source = parse_source(s["source"])
        meaning = parse_meaning(s["meaning"])
        assert decide(source.pointing, source.labels, meaning, resolve_hint).text == s["target"]
        for arg in meaning.args:  # span-constrained decoding needs every argument said as is
            assert _is_span(arg.lstrip("#"), _utterance(s)), s


def test_same_seed_same_samples_other_seed_other_noise():
    first = [s.as_dict() for s in generate_split(epic_dir(), "validation", 400, seed=9)]
    again = [s.as_dict() for s in generate_split(epic_dir(), "validation", 400, seed=9)]
    other = [s.as_dict() for s in generate_split(epic_dir(), "validation", 400, seed=10)]
    assert first == again
    assert [s["source"] for s in first if "typo" in s["capabilities"]] != \
        [s["source"] for s in other if "typo" in s["capabilities"]]


# ---- verb lexicon ---------------------------------------------------------------------
def test_phrasal_verbs_split_their_particle_around_a_pronoun():
    rng = random.Random(0)
    assert one_entity_clause(VerbForm.parse("switch-off"), "it", rng, "turn-off") == "switch it off"
    assert one_entity_clause(VerbForm.parse("shut-down"), "that", rng, "turn-off") == "shut that down"
    said = {one_entity_clause(VerbForm.parse("turn-down"), "the radio", random.Random(i), "turn-down")
            for i in range(30)}
    assert said == {"turn the radio down", "turn down the radio"}
    assert one_entity_clause(VerbForm.parse("get rid of {x}"), "it", rng, "throw") == "get rid of it"
    assert VerbForm.parse("get rid of {x}").name == "get rid of {x}"


def test_lexicon_words_mean_their_verb_class(samples):
    lexicon = verb_lexicon()
    names = {verb: {e.form.name for e in entries} for verb, entries in lexicon.items()}
    used = _with(samples, "verb_lexicon")
    assert len({s["surface_verb"] for s in used}) >= 80
    for s in used:
        if "typo" in s["capabilities"]:
            continue  # the verb may carry the slip
        verb = parse_meaning(s["meaning"]).verb
        delivered = verb == "carry" and s["surface_verb"] == "grab"  # "grab the cup for me"
        assert delivered or s["surface_verb"] in names[verb], s
        form = VerbForm.parse(s["surface_verb"])
        text = form.template.split("{x}")[0] if form.template else form.base
        assert text.strip() in _utterance(s), s
    split = [s for s in used if "-" in s["surface_verb"] and s["pointed_slot"] == 0
             and re.search(r"\b(it|this|that) (up|down|off|on|out|away|over)\b", _utterance(s))]
    assert split, "no phrasal verb split around a pronoun"


def test_restricted_words_only_for_their_objects():
    builder = Wording()
    builder.shares = {"verb_lexicon": 1.0, "verb_lexicon_two": 1.0}
    narration = None
    carrot = Task("turn-off", (VerbForm.parse("turn-off"),), (Thing("carrot", "vegetables", "carrot"),), None, narration)
    radio = Task("turn-off", (VerbForm.parse("turn-off"),), (Thing("radio", "appliances", None),), None, narration)
    rng = random.Random(1)
    carrot_words = {builder.lexicon_form(carrot, rng, []).name for _ in range(300)}
    radio_words = {builder.lexicon_form(radio, rng, []).name for _ in range(300)}
    assert "mute" not in carrot_words and "mute" in radio_words
    two = {builder.lexicon_form(radio, rng, [], two=True).name for _ in range(200)}
    assert not any("{x}" in w for w in two)


def test_a_lexicon_class_that_is_no_verb_class_is_refused(tmp_path):
    from dialog_agent.domains import load_domain

    (tmp_path / "gen.yaml").write_text("verb_lexicon: {jump-around: [hop]}\n", encoding="utf-8")
    (tmp_path / "domain.yaml").write_text("domain: hop\nskills: {carry: {}}\nobjects: {cup: {}}\n"
                                          "generator: gen.yaml\n", encoding="utf-8")
    with pytest.raises(ValueError, match="'jump-around' is not a skill of the domain"):
        verb_lexicon(domain=load_domain(tmp_path))


# ---- pronoun containers and instruments -----------------------------------------------
def test_instrument_said_first_is_the_second_argument(samples):
    framed = _with(samples, "instrument_frame")
    assert len(framed) >= 10
    for s in framed:
        meaning = parse_meaning(s["meaning"])
        assert len(meaning.args) == 2, s
        if "typo" not in s["capabilities"]:
            assert re.search(r"\b(use|take|grab|using)\b", _utterance(s)), s
    pointed = [s for s in framed if parse_meaning(s["meaning"]).args[1] == "#"]
    assert pointed, "no pointed pronoun instrument ('use that to cut the paper')"
    assert all(parse_meaning(s["meaning"]).grounded_index == 1 for s in pointed)


def test_pointed_container_named_by_a_pronoun(samples):
    found = [s for s in samples if s["pointed_slot"] == 1 and parse_meaning(s["meaning"]).args[1] == "#"
             and re.search(r"\b(in|into|onto|on|inside) (it|this|that)\b", _utterance(s))]
    assert len(found) >= 5
    some = [s for s in _with(samples, "partitive") if re.search(r"\bsome\b", _utterance(s))]
    assert some and all(parse_meaning(s["meaning"]).args[0] != "#" for s in some)
    assert all(not a.startswith("some ") for s in some for a in parse_meaning(s["meaning"]).args)


# ---- adjuncts ---------------------------------------------------------------------------
def _adjuncts() -> list[str]:
    table = language()["adjuncts"]
    phrases = [p for pool in table["by_verb"].values() for p in pool]
    return sorted(set(phrases + table["purpose"] + table["any"] + table["front"]), key=len, reverse=True)


def test_adjuncts_are_never_arguments(samples):
    with_adjunct = _with(samples, "adjunct")
    assert len(with_adjunct) > 0.08 * len(samples)
    phrases = [p for p in _adjuncts() if len(p.split()) > 1]
    seen = 0
    for s in with_adjunct:
        utterance = _utterance(s)
        said = [p for p in phrases if p in utterance]
        seen += bool(said)
        for arg in parse_meaning(s["meaning"]).args:
            for phrase in said:
                assert phrase not in arg and not (set(_words(arg)) & set(_words(phrase)) - {"the", "a", "it"}
                                                  and not _is_span(arg, utterance.replace(phrase, " "))), s
    assert seen > 0.4 * len(with_adjunct)
    cut = [s for s in with_adjunct if "into small pieces" in _utterance(s) or "in half" in _utterance(s)]
    assert all(parse_meaning(s["meaning"]).verb in ("cut", "divide", "fold") for s in cut if
               "in half" in _utterance(s) or "into small pieces" in _utterance(s))


def test_a_word_said_once_is_not_repeated_by_an_adjunct(samples):
    for s in samples:
        for word in ("now", "please", "again", "quickly"):
            assert _words(_utterance(s)).count(word) <= 1, s


# ---- reasons and two-sentence requests --------------------------------------------------
def test_reasons_come_before_or_after_and_name_no_argument(samples):
    reasons = sorted({r.lower() for pool in language()["reasons"].values() for r in pool}, key=len, reverse=True)
    given = _with(samples, "reason")
    assert 0.04 < len(given) / len(samples) < 0.15
    two_sentences = before = after = 0
    for s in given:
        if "typo" in s["capabilities"]:
            continue  # the reason may carry the slip
        utterance = _utterance(s)
        said = next((r for r in reasons if r in utterance), None)
        assert said is not None, s
        before += utterance.startswith(said)
        after += not utterance.startswith(said)
        two_sentences += bool(re.search(re.escape(said) + r"\. \w", utterance))
        for arg in parse_meaning(s["meaning"]).args:
            assert _is_span(arg.lstrip("#"), utterance.replace(said, " ")), s
    assert before and after and two_sentences
    raw = [parse_source(s["source"]).utterance for s in given]
    assert any(re.search(r"\. [A-Z]", u) for u in raw)  # "I'm cold. Could you close that?"


# ---- typing noise -----------------------------------------------------------------------
def test_typo_changes_one_unprotected_word_by_one_letter():
    text = "could you please open the refrigerator"
    for seed in range(50):
        out = typo(text, {"refrigerator"}, random.Random(seed))
        if out is None:
            continue
        before, after = text.split(), out.split()
        changed = [(a, b) for a, b in zip(before, after) if a != b]
        assert len(before) == len(after) and len(changed) == 1
        old, new = changed[0]
        assert old != "refrigerator" and old[0] == new[0] and abs(len(old) - len(new)) <= 1
    assert typo("put it in", set(), random.Random(0)) is None  # no word of four letters
    assert typo(text, set(), random.Random(3)) == typo(text, set(), random.Random(3))


def test_random_capitals_keep_the_words():
    text = "let's open the fridge, please"
    outs = {random_capitals(text, random.Random(seed)) for seed in range(40)}
    assert all(o.lower() == text for o in outs)
    assert text.upper() in outs and "Let's Open The Fridge, Please" in outs


def test_noise_is_a_small_share_and_spares_the_arguments(samples):
    typos = _with(samples, "typo")
    capitals = _with(samples, "casing")
    assert 0.02 < len(typos) / len(samples) < 0.1 and 0.01 < len(capitals) / len(samples) < 0.06
    for s in typos:
        meaning = parse_meaning(s["meaning"])
        for arg in meaning.args:
            assert _is_span(arg.lstrip("#"), _utterance(s)), s
        if s["hint"]:
            assert _is_span(s["hint"], _utterance(s)), s
    assert any(u != u.lower() and u.upper() == u for u in (parse_source(s["source"]).utterance for s in capitals))
