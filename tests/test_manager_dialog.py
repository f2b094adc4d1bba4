"""Dialog behaviour beyond the textbook cases (issue 13): attributes said in the request,
corrections after a call, the second object, out-of-scope input, narrowing feedback and the
pointing-window notes. A table NLU gives the meaning; the real attribute clarifier and the
real `decide` do the rest."""
import pytest

import prompts
from dialog_agent.clarifiers.attribute import AttributeClarifier
from dialog_agent.dialog.manager import DialogManager, DialogState
from dialog_agent.dialog.utterances import narrowed_question
from dialog_agent.perception.timeline import TimelineProvider
from dialog_agent.dialog.state import ConversationState, DialogSettings, EventKind, TurnKind
import dialog_fakes
from dialog_fakes import FakeClock, entry

RED_CUP = entry(1, "cup", "red", x=0)
GREEN_CUP = entry(2, "cup", "green", x=100)
APPLE = entry(3, "apple", "red", x=200)
WHITE_BOWL = entry(4, "bowl", "white", x=300)
BLUE_BOWL = entry(5, "bowl", "blue", x=400)
OTHER_WHITE_BOWL = entry(6, "bowl", "white", x=500)
GREEN_BOTTLE = entry(7, "bottle", "green", x=600)

MEANINGS = {
    "bring me the red cup": "carry #red cup",
    "bring me the green one": "carry #green",
    "hand me the cup on the right": "carry right, #cup",
    "bring me the red thermos": "carry #red thermos",
    "bring me that": "carry #",
    "bring me that cup": "carry #cup",
    "wash the white bowl": "wash #white bowl",
    "put this in the bowl": "insert #, bowl",
    "put this in the blue bowl": "insert #, blue bowl",
    "fill that cup with water": "fill #cup, water",
    "open the fridge": "open fridge",
}


class TableNLU(dialog_fakes.TableNLU):
    meanings = MEANINGS


OBJECTS = (RED_CUP, GREEN_CUP, APPLE, WHITE_BOWL, BLUE_BOWL, OTHER_WHITE_BOWL, GREEN_BOTTLE)


def make(pointed, objects=OBJECTS, **options):
    clock = FakeClock(100.0)
    provider = TimelineProvider(objects, [(0.0, pointed)])
    nlu = TableNLU()
    manager = DialogManager(nlu, AttributeClarifier(), provider, clock=clock, **options)
    return manager, manager.start(), nlu, clock


# ----------------------------------------------------------------- attributes in the request

@pytest.mark.parametrize("text, grounded", [("bring me the red cup", 1),
                                            ("bring me the green one", 2)])
def test_an_attribute_in_the_request_grounds_one_candidate(text, grounded):
    manager, cid, _, _ = make([1, 2])
    turn = manager.say(cid, text)
    assert (turn.kind, turn.text, turn.grounded.id) == ("api_call", "carry #cup", grounded)


def test_an_argument_that_only_describes_is_dropped_from_the_call():
    manager, cid, _, _ = make([1, 2])
    turn = manager.say(cid, "hand me the cup on the right")
    assert (turn.text, turn.grounded.id) == ("carry #cup", 2)


def test_an_attribute_of_an_object_that_is_not_there_grounds_nothing():
    """"the red thermos" is no red cup: the NLU's own response stays."""
    manager, cid, _, _ = make([1, 2])
    turn = manager.say(cid, "bring me the red thermos")
    assert turn.kind == "question" and turn.grounded is None
    assert "thermos" in turn.text


def test_only_the_kind_named_keeps_the_design_question():
    manager, cid, _, _ = make([1, 2, 3])
    turn = manager.say(cid, "bring me that cup")
    assert turn.text == prompts.sentence("responses", "multiple_hint", X="cup", X_plural="cups")


def test_a_request_attribute_fitting_several_narrows_and_names_them():
    manager, cid, _, _ = make([4, 5, 6])
    turn = manager.say(cid, "wash the white bowl")
    assert turn.text == "Which white bowl do you mean: the left one or the right one?"
    assert [e.id for e in manager.state(cid).cache.entries] == [4, 6]
    done = manager.say(cid, "the right one")
    assert (done.text, done.grounded.id) == ("wash #bowl", 6)


# ----------------------------------------------------------------- corrections

def test_a_correction_moves_to_the_next_candidate_with_the_same_call():
    manager, cid, nlu, _ = make([1, 2, 3])
    manager.say(cid, "bring me the red cup")
    calls = len(nlu.calls)
    turn = manager.say(cid, "no, the other one")
    assert (turn.kind, turn.text, turn.grounded.id) == ("api_call", "carry #cup", 2)
    assert len(nlu.calls) == calls  # the call is reused, not re-read
    apple = manager.say(cid, "not that one")  # no cup left: the other kind is next
    assert (apple.text, apple.grounded.id) == ("carry #apple", 3)
    none_left = manager.say(cid, "the other one")
    assert none_left.kind == "info" and manager.state(cid).state is DialogState.IDLE


def test_a_correction_keeps_the_other_argument():
    manager, cid, _, _ = make([1, 2])
    first = manager.say(cid, "fill that cup with water")
    assert first.kind == "question"  # two cups
    manager.say(cid, "the red one")
    turn = manager.say(cid, "wrong cup")
    assert (turn.text, turn.grounded.id) == ("fill #cup, water", 2)


def test_a_correction_is_confirmed_first_in_confirm_mode():
    manager, cid, _, _ = make([1, 2], confirm=True)
    manager.say(cid, "bring me the red cup")
    assert manager.say(cid, "yes").grounded.id == 1
    ask = manager.say(cid, "no, the other one")
    assert (ask.kind, ask.text) == ("confirmation", "Do you mean the green cup?")
    done = manager.say(cid, "yes")
    assert (done.kind, done.grounded.id) == ("api_call", 2)


def test_without_a_grounded_call_there_is_nothing_to_correct():
    manager, cid, nlu, _ = make([])
    manager.say(cid, "open the fridge")
    turn = manager.say(cid, "no, the other one")
    assert turn.kind == "info" and turn.api_call is None


# ----------------------------------------------------------------- the second object

def test_one_visible_second_object_travels_with_the_result():
    objects = (APPLE, WHITE_BOWL, RED_CUP)
    manager, cid, _, _ = make([3], objects=objects)
    turn = manager.say(cid, "put this in the bowl")
    assert (turn.text, turn.grounded.id) == ("insert #apple, bowl", 3)
    assert (turn.second.id, turn.second.bbox) == (4, WHITE_BOWL.bbox)
    assert turn.to_dict()["second"]["id"] == 4


def test_several_second_objects_are_asked_about_and_the_answer_resolves():
    manager, cid, _, _ = make([3])
    ask = manager.say(cid, "put this in the bowl")
    assert ask.text == prompts.sentence("responses", "which_one_class", A="bowl")
    assert manager.state(cid).state is DialogState.AWAITING_CLARIFICATION
    narrowed = manager.say(cid, "the white one")
    assert narrowed.text == "Which white bowl do you mean: the left one or the right one?"
    done = manager.say(cid, "the left one")
    assert (done.text, done.grounded.id, done.second.id) == ("insert #apple, bowl", 3, 4)


def test_the_words_of_the_argument_pick_the_second_object_at_once():
    manager, cid, _, _ = make([3])
    turn = manager.say(cid, "put this in the blue bowl")
    assert (turn.kind, turn.second.id) == ("api_call", 5)


def test_pointing_answers_the_second_object_question(tmp_path):
    clock = FakeClock(100.0)
    provider = TimelineProvider(OBJECTS, [(0.0, [3]), (101.0, [5])])
    manager = DialogManager(TableNLU(), AttributeClarifier(), provider, clock=clock)
    cid = manager.start()
    assert manager.say(cid, "put this in the bowl").kind == "question"
    clock.advance(1.0)
    turn = manager.poll(cid)
    assert (turn.kind, turn.grounded.id, turn.second.id) == ("api_call", 3, 5)


def test_no_visible_second_object_leaves_the_call_as_it_is():
    manager, cid, _, _ = make([3], objects=(APPLE, RED_CUP))
    turn = manager.say(cid, "put this in the bowl")
    assert (turn.text, turn.second) == ("insert #apple, bowl", None)


def test_a_held_second_object_question_survives_a_save_and_load():
    manager, cid, _, _ = make([3])
    manager.say(cid, "put this in the bowl")
    state = ConversationState.from_dict(manager.export_json(cid))
    assert [e.id for e in state.second.candidates] == [4, 5, 6]
    assert state.second.call.format() == "insert #apple, bowl"


# ----------------------------------------------------------------- out of scope

JUNK = ["what's the weather like?", "I'm thirsty", "hello", "thanks a lot", "🍎🍎",
        "asdf qwer", "!!!", "how are you", "I am so tired", "12345"]


@pytest.mark.parametrize("text", JUNK)
def test_input_that_asks_for_nothing_never_reaches_the_nlu(text):
    manager, cid, nlu, _ = make([1, 2])
    turn = manager.say(cid, text)
    assert turn.kind == "info" and turn.api_call is None
    assert nlu.calls == []
    assert manager.state(cid).state is DialogState.IDLE
    assert any(e.kind == EventKind.OUT_OF_SCOPE for e in manager.state(cid).events)


def test_a_need_gets_a_suggestion_and_a_question_says_what_the_robot_can_do():
    manager, cid, _, _ = make([1, 2])
    assert manager.say(cid, "I'm thirsty").text == prompts.load("dialog")["needs"]["thirsty"]
    assert manager.say(cid, "what is the weather?").text == prompts.sentence(
        "dialog", "out_of_scope_question")


def test_never_mind_with_nothing_open_gets_a_natural_reply():
    manager, cid, _, _ = make([1, 2])
    turn = manager.say(cid, "never mind")
    assert turn.text == prompts.sentence("dialog", "nothing_to_cancel")


def test_an_answer_to_an_open_question_is_not_checked_for_a_request():
    manager, cid, _, _ = make([1, 2])
    manager.say(cid, "bring me that")
    assert manager.say(cid, "the green one").grounded.id == 2


# ----------------------------------------------------------------- narrowing and the window

def test_the_narrowed_question_names_different_objects_by_name():
    assert narrowed_question([GREEN_BOTTLE, GREEN_CUP]) == (
        "Which one do you mean: the green cup or the green bottle?")
    four = [entry(i, "cup", "red", x=100 * i) for i in range(4)]
    assert narrowed_question(four).startswith("Which red cup do you mean: the first one from")


def test_gesture_notes_say_why_a_gesture_answered_nothing_with_the_real_time():
    clock = FakeClock(100.0)
    provider = TimelineProvider(OBJECTS, [(0.0, [1, 2]), (101.0, [1, 2]), (104.5, [1])])
    manager = DialogManager(TableNLU(), AttributeClarifier(), provider, clock=clock)
    cid = manager.start()
    manager.say(cid, "bring me that")
    clock.advance(1.0)
    assert manager.poll(cid) is None
    assert manager.gesture_note(cid) == prompts.sentence("dialog", "gesture_same")
    clock.advance(3.5)
    assert manager.poll(cid) is None
    assert manager.gesture_note(cid) == prompts.sentence("dialog", "gesture_late",
                                                         elapsed="4.5", window="3")


def test_the_settings_are_declared_once_and_checked_once():
    assert DialogSettings().problems() == []
    assert [name for name, _ in DialogSettings(max_rounds=0, pointing_window_s=0).problems()] \
        == ["max_rounds", "pointing_window_s"]
    with pytest.raises(ValueError, match="max_rounds: expected a whole number >= 1"):
        DialogManager(TableNLU(), None, None, max_rounds=0)
    assert TurnKind.API_CALL == "api_call" and f"{TurnKind.INFO}" == "info"


def test_a_correction_finds_another_of_the_kind_in_the_scene_when_none_is_pointed_at():
    manager, cid, _, _ = make([1])
    assert manager.say(cid, "bring me that cup").grounded.id == 1
    turn = manager.say(cid, "the other cup")
    assert (turn.text, turn.grounded.id) == ("carry #cup", 2)


def test_a_correction_that_describes_what_no_object_has_moves_nowhere():
    manager, cid, _, _ = make([1, 3])
    manager.say(cid, "bring me the red cup")
    turn = manager.say(cid, "no, the purple one")
    assert turn.kind == "info" and manager.state(cid).state is DialogState.IDLE


def test_a_better_gesture_that_keeps_several_is_acknowledged_too():
    clock = FakeClock(100.0)
    provider = TimelineProvider(OBJECTS, [(0.0, [4, 5, 6]), (101.0, [4, 6])])
    manager = DialogManager(TableNLU(), AttributeClarifier(), provider, clock=clock)
    cid = manager.start()
    assert manager.say(cid, "bring me that").text == "Which bowl do you mean?"
    clock.advance(1.0)
    turn = manager.poll(cid)
    assert turn.text == "Which white bowl do you mean: the left one or the right one?"


def test_a_no_followed_by_a_new_request_is_that_request():
    from dialog_agent.dialog.utterances import is_correction

    assert is_correction("no, the green one") and is_correction("bring me the other one")
    assert not is_correction("no, bring me the banana")


def test_a_call_with_an_argument_nobody_said_never_goes_out():
    """Whatever slips past the request check, a call about words the user did not say is
    not acted on (the generic question instead)."""
    class Inventing(TableNLU):
        def meaning(self, source):
            return "turn-on television"

    clock = FakeClock(100.0)
    manager = DialogManager(Inventing(), AttributeClarifier(), TimelineProvider(OBJECTS, []),
                            clock=clock)
    cid = manager.start()
    turn = manager.say(cid, "please switch the light on")
    assert turn.malformed and turn.api_call is None
