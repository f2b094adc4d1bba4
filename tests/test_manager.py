"""The dialog manager (DESIGN §5) with a fake NLU and clarifier: clarification by words and
by a better pointing gesture, the 3-second window, the round limit, malformed NLU output,
several conversations at once."""
import json

import pytest

import prompts
from dialog_agent.dialog.manager import DialogManager, DialogState
from dialog_agent.perception.base import PointingUpdate
from dialog_agent.perception.timeline import TimelineProvider
from dialog_agent.dialog.state import CLARIFIER_KEPT, MALFORMED_NLU, PERCEPTION, USER_SAID, ConversationState
from dialog_fakes import BrokenNLU, FakeClock, FakeNLU, WordClarifier, entry

RED_CUP = entry(1, "cup", "red", x=0)
GREEN_CUP = entry(2, "cup", "green", x=100)
APPLE = entry(3, "apple", "red", x=200)
BOWL = entry(4, "bowl", "white", x=300)
OBJECTS = (RED_CUP, GREEN_CUP, APPLE, BOWL)


def make(events=((0.0, [1, 2]),), nlu=None, **options):
    clock = FakeClock(100.0)
    provider = TimelineProvider(OBJECTS, events)
    nlu = nlu or FakeNLU()
    manager = DialogManager(nlu, WordClarifier(), provider, clock=clock, **options)
    return manager, nlu, provider, clock


def test_query_with_one_fitting_candidate_is_a_grounded_api_call():
    manager, nlu, _, _ = make(events=[(0.0, [3])])
    cid = manager.start()
    turn = manager.say(cid, "bring me this apple")
    assert turn.kind == "api_call"
    assert turn.text == "carry #apple"
    assert turn.api_call.format() == "carry #apple"
    assert (turn.grounded.id, turn.grounded.label, turn.grounded.bbox) == (3, "apple", APPLE.bbox)
    assert turn.state is DialogState.RESOLVED
    assert nlu.calls == ["yes | apple | bring me this apple"]


def test_no_pointing_gives_plain_call_without_grounding():
    manager, nlu, _, _ = make(events=[])
    cid = manager.start()
    turn = manager.say(cid, "open the fridge")
    assert (turn.kind, turn.text, turn.grounded) == ("api_call", "open fridge", None)
    assert nlu.calls == ["no |  | open the fridge"]


def test_clarification_by_words_reruns_the_original_query_on_the_filtered_cache():
    manager, nlu, _, _ = make()
    cid = manager.start()
    first = manager.say(cid, "bring me that cup")
    assert first.kind == "question"
    assert first.text == prompts.sentence("responses", "multiple_hint", X="cup", X_plural="cups")
    state = manager.state(cid)
    assert state.state is DialogState.AWAITING_CLARIFICATION
    assert state.original_query == "bring me that cup"
    assert state.last_response == first.text

    second = manager.say(cid, "the green one")
    assert second.kind == "api_call"
    assert second.text == "carry #cup"
    assert second.grounded.id == 2 and second.grounded.bbox == GREEN_CUP.bbox
    # The NLU saw the ORIGINAL query with the narrowed cache, never the clarification.
    assert nlu.calls == ["yes | cup, cup | bring me that cup", "yes | cup | bring me that cup"]
    state = manager.state(cid)
    assert state.state is DialogState.RESOLVED and state.rounds == 1
    kept = [e for e in state.events if e.kind == CLARIFIER_KEPT]
    assert kept and kept[-1].data["kept"] == [2] and kept[-1].data["text"] == "the green one"


def test_after_resolution_a_new_query_sees_the_whole_gesture_again():
    manager, nlu, _, _ = make()
    cid = manager.start()
    manager.say(cid, "bring me that cup")
    manager.say(cid, "the red one")
    turn = manager.say(cid, "wash that cup")
    assert turn.kind == "question"  # both cups are candidates again
    assert nlu.calls[-1] == "yes | cup, cup | wash that cup"
    assert manager.state(cid).original_query == "wash that cup"


def test_better_pointing_within_the_window_reruns_the_nlu():
    manager, nlu, provider, clock = make(events=[(0.0, [1, 2]), (102.5, [2])])
    cid = manager.start()
    question = manager.say(cid, "bring me that cup")  # asked at t=100
    assert question.kind == "question"
    clock.advance(2.5)
    turn = manager.poll(cid)
    assert turn is not None and turn.kind == "api_call"
    assert turn.text == "carry #cup" and turn.grounded.id == 2
    assert nlu.calls[-1] == "yes | cup | bring me that cup"
    assert manager.state(cid).rounds == 1
    assert any(e.kind == PERCEPTION and e.data["ids"] == [2] for e in manager.state(cid).events)


def test_hand_going_down_within_the_window_is_no_answer():
    manager, nlu, provider, clock = make()
    cid = manager.start()
    assert manager.say(cid, "bring me that cup").kind == "question"
    calls = len(nlu.calls)
    no_gesture = PointingUpdate(at=clock.now + 1.0, pointing=False, candidates=())
    assert manager.perceive(cid, no_gesture) is None
    assert len(nlu.calls) == calls
    assert manager.state(cid).state == DialogState.AWAITING_CLARIFICATION


def test_pointing_after_the_window_updates_the_cache_but_does_not_rerun():
    manager, nlu, provider, clock = make(events=[(0.0, [1, 2]), (103.5, [2])])
    cid = manager.start()
    manager.say(cid, "bring me that cup")
    calls = len(nlu.calls)
    clock.advance(3.5)
    assert manager.poll(cid) is None
    assert len(nlu.calls) == calls
    state = manager.state(cid)
    assert state.state is DialogState.AWAITING_CLARIFICATION
    assert [e.id for e in state.cache.entries] == [2]
    # The next utterance is still a clarification, on the new cache.
    turn = manager.say(cid, "the cup")
    assert turn.kind == "api_call" and turn.grounded.id == 2


def test_perceive_uses_the_window_on_the_manager_clock():
    manager, nlu, provider, clock = make()
    cid = manager.start()
    manager.say(cid, "bring me that cup")
    late = PointingUpdate(at=clock.now + 3.01, pointing=True, candidates=(RED_CUP,))
    assert manager.perceive(cid, late) is None
    manager2, _, _, clock2 = make()
    cid2 = manager2.start()
    manager2.say(cid2, "bring me that cup")
    on_time = PointingUpdate(at=clock2.now + 3.0, pointing=True, candidates=(RED_CUP,))
    turn = manager2.perceive(cid2, on_time)
    assert turn is not None and turn.grounded.id == 1


def test_repeated_identical_gesture_keeps_the_clarified_cache():
    """A continuously running perception repeats the same gesture; that must not undo what
    the clarifier narrowed, nor re-run the NLU."""
    manager, nlu, _, clock = make(events=[(0.0, [1, 2, 3])])
    cid = manager.start()
    manager.say(cid, "bring me that")  # cup, cup, apple -> point or describe
    manager.say(cid, "the red one")  # red cup + red apple stay
    assert [e.id for e in manager.state(cid).cache.entries] == [1, 3]
    calls = len(nlu.calls)
    same = PointingUpdate(at=clock.now + 1, pointing=True, candidates=(RED_CUP, GREEN_CUP, APPLE))
    assert manager.perceive(cid, same) is None
    assert len(nlu.calls) == calls
    assert [e.id for e in manager.state(cid).cache.entries] == [1, 3]


def test_round_limit_gives_up_with_the_prompt_sentence():
    manager, nlu, _, _ = make(max_rounds=2)
    cid = manager.start()
    assert manager.say(cid, "bring me that cup").kind == "question"
    assert manager.say(cid, "the cup").kind == "question"  # keeps both: still ambiguous
    turn = manager.say(cid, "the cup please")
    assert turn.kind == "gave_up"
    assert turn.text == prompts.sentence("dialog", "gave_up")
    assert manager.state(cid).state is DialogState.GAVE_UP
    assert manager.state(cid).rounds == 2
    # After giving up, the next utterance is a new query.
    assert manager.say(cid, "open the fridge").text == "open fridge"


def test_clarifier_keeping_nothing_keeps_the_candidates_and_asks_again():
    manager, nlu, _, _ = make()
    cid = manager.start()
    question = manager.say(cid, "bring me that cup")
    calls = len(nlu.calls)
    turn = manager.say(cid, "the purple one")
    assert turn.kind == "question"
    assert turn.text == prompts.sentence("dialog", "clarifier_kept_none", question=question.text)
    assert len(nlu.calls) == calls
    assert [e.id for e in manager.state(cid).cache.entries] == [1, 2]
    assert manager.say(cid, "the red one").grounded.id == 1


def test_malformed_nlu_output_becomes_the_generic_question_and_is_logged():
    nlu = BrokenNLU("carry carry #")
    manager, _, _, _ = make(nlu=nlu)
    cid = manager.start()
    turn = manager.say(cid, "bring me that cup")
    assert turn.kind == "question" and turn.malformed
    assert turn.text == prompts.sentence("dialog", "malformed_nlu")
    assert turn.api_call is None
    state = manager.state(cid)
    assert state.state is DialogState.IDLE  # the rephrased request is a new query
    bad = [e for e in state.events if e.kind == MALFORMED_NLU]
    assert len(bad) == 1 and bad[0].data["meaning"] == "carry carry #"
    assert "malformed" in bad[0].data["error"]
    assert bad[0].data["source"] == "yes | cup, cup | bring me that cup"


class OutOfRangeNLU:
    """Decides a call grounded in a candidate the source does not have."""

    def predict_detailed(self, sources, *, num_beams=4):
        from dialog_agent.decision import Decision
        from dialog_agent.nlu.base import NluPrediction
        from dialog_agent.nlu_io import ApiCall

        call = ApiCall("carry", ("#banana",))
        return [NluPrediction(source=s, decision=Decision(call.format(), grounded=7, call=call))
                for s in sources]


def test_grounded_index_that_is_not_a_candidate_counts_as_malformed():
    manager, _, _, _ = make(nlu=OutOfRangeNLU())
    cid = manager.start()
    turn = manager.say(cid, "bring me that cup")
    assert turn.malformed and turn.kind == "question" and turn.grounded is None
    assert any(e.kind == MALFORMED_NLU for e in manager.state(cid).events)


def test_empty_utterance_is_an_info_turn_without_nlu_call():
    manager, nlu, _, _ = make()
    cid = manager.start()
    turn = manager.say(cid, "   ")
    assert turn.kind == "info"
    assert turn.text == prompts.sentence("dialog", "empty_utterance")
    assert nlu.calls == []
    assert manager.state(cid).state is DialogState.IDLE


def test_two_conversations_interleaved_keep_their_own_state():
    manager, nlu, provider, clock = make()
    a = manager.start("a")
    b = manager.start("b")
    assert manager.say(a, "bring me that cup").kind == "question"
    assert manager.say(b, "open the fridge").kind == "api_call"
    turn_b = manager.say(b, "wash that cup")
    assert turn_b.kind == "question"
    # "the red one" in a, "the green one" in b: each resolves against its own state.
    turn_a = manager.say(a, "the red one")
    turn_b = manager.say(b, "the green one")
    assert (turn_a.text, turn_a.grounded.id) == ("carry #cup", 1)
    assert (turn_b.text, turn_b.grounded.id) == ("wash #cup", 2)
    assert manager.state(a).original_query == "bring me that cup"
    assert manager.state(b).original_query == "wash that cup"
    said_a = [e.data["text"] for e in manager.state(a).events if e.kind == USER_SAID]
    assert said_a == ["bring me that cup", "the red one"]
    assert sorted(manager.conversations()) == ["a", "b"]


def test_a_provider_update_reaches_every_conversation():
    manager, nlu, provider, clock = make(events=[(0.0, [1, 2])])
    a, b = manager.start("a"), manager.start("b")
    provider.add(clock.now + 1, [3])
    clock.advance(1)
    manager.poll(a)
    manager.poll(b)
    assert [e.id for e in manager.state(a).cache.entries] == [3]
    assert [e.id for e in manager.state(b).cache.entries] == [3]


def test_export_json_round_trips_through_json_text():
    manager, _, _, _ = make()
    cid = manager.start()
    manager.say(cid, "bring me that cup")
    manager.say(cid, "the red one")
    exported = manager.export_json(cid)
    text = json.dumps(exported)
    again = ConversationState.from_dict(json.loads(text))
    assert again.state is DialogState.RESOLVED
    assert again.original_query == "bring me that cup"
    assert [t.text for t in again.turns] == ["I see multiple cups. Which cup do you mean?", "carry #cup"]
    assert again.turns[-1].grounded.id == 1
    assert [e.kind for e in again.events] == [e.kind for e in manager.state(cid).events]
    assert exported["events"][0]["at"] == 100.0  # times come from the injected clock


def test_reset_returns_to_idle_and_keeps_the_gesture():
    manager, _, _, _ = make()
    cid = manager.start()
    manager.say(cid, "bring me that cup")
    manager.reset(cid)
    state = manager.state(cid)
    assert state.state is DialogState.IDLE and state.original_query is None
    assert [e.id for e in state.cache.entries] == [1, 2]
    # a query now, not a clarification
    assert manager.say(cid, "bring me the red one").kind == "api_call"


def test_unknown_conversation_is_a_clear_error():
    manager, _, _, _ = make()
    with pytest.raises(KeyError, match="unknown conversation 'nope'"):
        manager.say("nope", "hello")


class DetailedNLU:
    """Like the T5 wrapper: `predict_detailed` says why an output was unusable."""

    def predict_detailed(self, sources, num_beams=4):
        from dialog_agent.nlu.base import NluPrediction

        return [NluPrediction(source=s, raw="carry ##", malformed="malformed argument '##'")
                for s in sources]


def test_raw_output_and_reason_of_a_detailed_nlu_are_logged():
    manager, _, _, _ = make(nlu=DetailedNLU())
    cid = manager.start()
    turn = manager.say(cid, "bring me that cup")
    assert turn.malformed and turn.text == prompts.sentence("dialog", "malformed_nlu")
    bad = [e for e in manager.state(cid).events if e.kind == MALFORMED_NLU][-1]
    assert bad.data["meaning"] == "carry ##"
    assert bad.data["malformed"] == "malformed argument '##'"


class ShortNLU:
    def predict_detailed(self, sources, *, num_beams=4):
        return []


def test_an_nlu_answer_of_the_wrong_length_is_treated_as_malformed():
    manager, _, _, _ = make(nlu=ShortNLU())
    cid = manager.start()
    turn = manager.say(cid, "bring me that cup")
    assert turn.malformed and manager.state(cid).state is DialogState.IDLE
    bad = [e for e in manager.state(cid).events if e.kind == MALFORMED_NLU][-1]
    assert "0 outputs for 1 sources" in bad.data["error"]


def test_demo_scene_with_the_attribute_clarifier_looks_at_pixels():
    """The embedded clarifier on a demo scene image: "the green one" picks the green cup."""
    from dialog_agent.clarifiers import make_clarifier
    from dialog_agent.perception.scene_file import SceneFileProvider, load_scene
    from dialog_agent.scenes import demo_scene_path

    scene = load_scene(demo_scene_path("kitchen_table"))
    green = next(o for o in scene.objects if o.attributes.get("colour") == "green" and o.label == "cup")
    manager = DialogManager(FakeNLU(), make_clarifier("attribute"), SceneFileProvider(scene),
                            clock=FakeClock())
    cid = manager.start()
    assert manager.say(cid, "bring me that cup").kind == "question"
    turn = manager.say(cid, "the green one")
    assert turn.kind == "api_call" and turn.text == "carry #cup"
    assert (turn.grounded.id, turn.grounded.bbox) == (green.id, green.bbox)


def test_a_pointing_update_counts_as_a_round():
    manager, nlu, provider, clock = make(events=[(0.0, [1, 2]), (101.0, [1, 2, 4])],
                                         max_rounds=1)
    cid = manager.start()
    assert manager.say(cid, "bring me that cup").kind == "question"
    clock.advance(1.0)
    turn = manager.poll(cid)  # cup, cup, bowl: still two cups -> the limit is reached
    assert turn.kind == "gave_up" and manager.state(cid).rounds == 1
    assert nlu.calls[-1] == "yes | cup, cup, bowl | bring me that cup"


@pytest.mark.parametrize("answer", ["never mind", "Cancel!", "forget it", "cancel that", "Never mind that."])
def test_cancel_drops_the_open_request(answer):
    manager, nlu, _, _ = make()
    cid = manager.start()
    manager.say(cid, "bring me that cup")
    calls = len(nlu.calls)
    turn = manager.say(cid, answer)
    assert (turn.kind, turn.text) == ("info", prompts.sentence("dialog", "cancelled"))
    assert manager.state(cid).state is DialogState.IDLE and len(nlu.calls) == calls
    assert manager.say(cid, "open the fridge").text == "open fridge"  # a new query


def test_cancel_is_only_the_whole_answer():
    manager, _, _, _ = make()
    cid = manager.start()
    manager.say(cid, "bring me that cup")
    assert manager.say(cid, "stop, the red one").kind == "api_call"
