"""What the recognizer expects: the objects in view are heard (the scene slot), words the
decoder places in its own padding are not words of the speaker, and the Kneser-Ney model
it is built on is a proper distribution."""
import math
import random
from types import SimpleNamespace

import pytest

from dialog_agent.dialog.utterance_parts import coordinator_phrases
from dialog_agent.speech.asr import Recognizer
from dialog_agent.speech.compounds import compound_lines, two_action_lines, two_object_lines
from dialog_agent.speech.domain_lm import build_corpus, model_paths, read_cmu
from dialog_agent.speech.ngram import KneserNey
from dialog_agent.speech.scene_slot import PLURAL_SLOT, SLOT, scene_names, slot_line
from speech_support import recognizer, spoken


@pytest.fixture(scope="module")
def asr():
    return recognizer()


def test_an_object_in_view_is_heard_where_the_plain_model_hears_another(asr):
    audio = spoken("give me that donut")
    asr.add_labels([])
    assert "donut" not in asr.transcribe(audio).text.split()  # heard as "bowl ..." without the scene
    asr.add_labels(["donut"])
    assert asr.transcribe(audio).text == "give me that donut"
    asr.add_labels(["bowl"])  # a new scene replaces the last one
    assert "donut" not in asr.transcribe(audio).text.split()


def test_a_synonym_of_an_object_in_view_is_heard_as_said(asr):
    audio = spoken("look at that phone")
    asr.add_labels([])
    assert asr.transcribe(audio).text != "look at that phone"
    asr.add_labels(["cell phone"])
    assert asr.transcribe(audio).text == "look at that phone"


def test_object_names_become_the_slot_in_the_corpus():
    assert slot_line("bring me the red mug please") == f"bring me the red {SLOT} please"
    assert slot_line("put the cell phone next to the cups") == f"put the {SLOT} next to the {PLURAL_SLOT}"
    assert slot_line("open the drawer") is None


def test_scene_names_are_the_labels_synonyms_and_plurals():
    names = scene_names(["cup", "zxqlamp", ""])
    assert names[SLOT][:2] == ["cup", "mug"] and "zxqlamp" in names[SLOT]
    assert "cups" in names[PLURAL_SLOT] and "mugs" in names[PLURAL_SLOT]
    assert scene_names([]) == {SLOT: [], PLURAL_SLOT: []}


def _segment(word, start, end, prob=0.1):
    return SimpleNamespace(word=word, start_frame=start, end_frame=end, prob=prob)


def test_words_in_the_padding_are_dropped_and_slot_variants_named():
    fake = Recognizer.__new__(Recognizer)
    fake._scene = {SLOT: ["cup", "mug"], PLURAL_SLOT: ["cups"]}
    segments = [_segment("<sil>", 0, 29), _segment("if", 5, 33), _segment("give", 28, 60, 0.5),
                _segment("me", 61, 70, 0.6), _segment(f"{SLOT}(2)", 71, 120, 0.7), _segment("us", 118, 140),
                _segment("</s>", 141, 150)]
    fake._decoder = SimpleNamespace(hyp=lambda: object(), seg=lambda: iter(segments))
    # the recording spans frames 30-125: "if" and "us" lie mostly in the padding
    # the posteriors are those of the words kept (the padding's "if" and "us" are not counted)
    assert fake._recorded_words(30, 125) == (["give", "me", "mug"], [0.5, 0.6, 0.7])
    fake._decoder = SimpleNamespace(hyp=lambda: None, seg=lambda: iter(()))
    assert fake._recorded_words(30, 125) == ([], [])


def test_kneser_ney_gives_each_context_a_distribution():
    lm = KneserNey(["bring me the cup", "bring me the mug", "bring the cup here", "put the cup down"])
    vocabulary = [w for (w,) in lm.prob[1]]
    for context in [("bring", "me"), ("the",), ("zebra", "the"), ()]:
        total = sum(lm.lower((*context, w)) if context else lm.prob[1][(w,)] for w in vocabulary)
        assert math.isclose(total, 1.0, rel_tol=1e-9), context
    # a context seen with one follower keeps most of its mass for it
    assert lm.lower(("bring", "me", "the")) > 0.7 > lm.lower(("bring", "me", "cup"))
    with pytest.raises(ValueError):
        KneserNey(["", "  "])


def test_padding_imitates_the_recordings_own_background():
    import numpy as np

    from dialog_agent.speech.asr import PAD_NOISE, noise_floor, room_tone

    rng = np.random.default_rng(1)
    burst = np.zeros(16000, np.float32)
    burst[4000:12000] = 0.5 * np.sin(np.arange(8000) / 5.0)
    noisy = (burst + rng.normal(0, 0.01, 16000)).astype(np.float32)
    pad = room_tone(np.random.default_rng(0), noisy, 4800, noise_floor(noisy))
    assert len(pad) == 4800 and abs(float(np.std(pad)) - 0.01) < 0.002  # the room, not the tone
    frames = {noisy[i:i + 160].tobytes() for i in range(0, 16000, 160)}
    assert all(pad[i:i + 160].tobytes() in frames for i in range(0, 4800, 160))
    silent = room_tone(np.random.default_rng(0), burst, 4800, noise_floor(burst))  # synthesised
    assert noise_floor(burst) == PAD_NOISE and abs(float(np.std(silent)) - PAD_NOISE) < 1e-6


def test_the_same_audio_gives_the_same_words_after_a_noisy_one(asr):
    import numpy as np

    from dialog_agent.speech.audio import Audio

    asr.add_labels(["cup"])
    clean = spoken("peel the banana")  # heard as "feel the banana" when the noise estimate stays
    first = asr.transcribe(clean).text
    noise = np.random.default_rng(0).normal(0, 0.1, len(clean.samples)).astype(np.float32)
    asr.transcribe(Audio(clean.samples + noise, clean.rate))
    assert asr.transcribe(clean).text == first


def test_requests_of_two_parts_are_made_from_the_corpus_requests():
    requests = ["wash the knife", "put it in the sink", "give me the apple", "open the drawer"]
    actions = two_action_lines(requests, 20, random.Random(0))
    joins = [phrase for phrase in coordinator_phrases() if phrase.startswith(("and", "then"))]
    assert len(actions) == 20 and len(set(actions)) > 1
    for line in actions:  # two different requests of the corpus, joined by a coordinator
        assert any(line == f"{a} {j} {b}" for a in requests for b in requests if a != b for j in joins), line
    objects = two_object_lines(requests, 5, random.Random(0))
    named = ("wash the knife", "put it in the sink", "give me the apple")  # one object name each
    assert len(objects) == 3
    for line in objects:  # a second object after the one named: "give me the apple and the cup"
        assert any(line.startswith(f"{r} and the ") for r in named), line
    assert two_object_lines(["open the drawer"], 5, random.Random(0)) == []  # names no object
    assert compound_lines(requests * 100, 0) == compound_lines(requests * 100, 0)  # seeded


def test_the_corpus_has_requests_of_two_parts():
    requests = ["wash the knife", "put it in the sink", "give me the apple", "open the drawer"] * 100
    lines = build_corpus(requests, read_cmu(model_paths()[1]), set())
    joins = [f" {phrase} " for phrase in coordinator_phrases()]
    assert any(line.startswith("open the drawer") and any(j in line for j in joins) for line in lines)
    assert any(line.startswith("give me the apple and the ") for line in lines)
