"""Conversation patterns of issue 22: a new request while a question is open, small talk,
pointing words without a gesture, reasons, two objects or actions in one utterance. A
table NLU gives the meaning of each request part; the real manager, steps, attribute
clarifier and DESIGN §3 decision do the rest."""
import pytest

import prompts
from dialog_agent.clarifiers.attribute import AttributeClarifier
from dialog_agent.dialog.manager import DialogManager, DialogState
from dialog_agent.dialog.state import ConversationState, EventKind, Turn, TurnKind
from dialog_agent.nlu_io import parse_meaning
from dialog_agent.perception.base import PointingUpdate
from dialog_agent.perception.timeline import TimelineProvider
import dialog_fakes
from dialog_fakes import FakeClock, entry

RED_CUP = entry(1, "cup", "red", x=0)
GREEN_CUP = entry(2, "cup", "green", x=100)
APPLE = entry(3, "apple", "red", x=200)
FORK = entry(4, "fork", "grey", x=300)
KNIFE = entry(5, "knife", "grey", x=400)
BOWL = entry(6, "bowl", "white", x=500)
OBJECTS = (RED_CUP, GREEN_CUP, APPLE, FORK, KNIFE, BOWL)

MEANINGS = {
    "bring me that": "carry #",
    "bring me that cup": "carry #cup",
    "hello, bring me that": "carry #",
    "give me the red cup": "carry #red cup",
    "wash the red cup": "wash #red cup",
    "throw that apple in the bin": "throw #apple, bin",
    "open the fridge": "open fridge",
    "no, open the fridge": "open fridge",
    "toss this": "throw #",
    "clean this thing": "wash thing",
    "pass me the knife": "carry #knife",
    "pass me the knife, i want to cut the apple": "cut #knife",
    "give me the fork": "carry #fork",
    "give me the knife": "carry #knife",
    "give me the fork and the knife": "carry #fork",
    "give me the cup": "carry #cup",
    "wash that knife": "wash #knife",
    "put the knife away": "put #knife",
    "put it away": "put #",
    "wash the green cup": "wash #green cup",
    "put the cup away": "put #cup",
    "bring me the apple": "carry #apple",
    "bring me those cups": "carry #cups",
}


class TableNLU(dialog_fakes.TableNLU):
    meanings = MEANINGS
    fold_case = True


def make(pointed, **options):
    clock = FakeClock(100.0)
    provider = TimelineProvider(OBJECTS, [(0.0, pointed)] if pointed is not None else [])
    nlu = TableNLU()
    manager = DialogManager(nlu, AttributeClarifier(), provider, clock=clock, **options)
    return manager, manager.start(), nlu, clock


def queries(nlu):
    return [source.rsplit("|", 1)[1].strip() for source in nlu.calls]


# ------------------------------------------------------------------ item 1


def test_a_request_for_another_object_drops_the_open_question():
    manager, cid, _, _ = make([1, 2])
    assert manager.say(cid, "bring me that").text == "Which cup do you mean?"
    turn = manager.say(cid, "throw that apple in the bin")
    assert turn.note == prompts.sentence("dialog", "question_dropped")
    assert manager.state(cid).original_query == "throw that apple in the bin"
    assert manager.state(cid).rounds == 0  # no round of the old question used up
    assert turn.text == "I only see cups. Please point exactly to the apple."


def test_a_request_with_another_verb_drops_the_question_and_goes_out():
    manager, cid, _, _ = make([1, 2])
    manager.say(cid, "bring me that")
    turn = manager.say(cid, "wash the red cup")
    assert turn.note is not None and turn.kind is TurnKind.API_CALL
    assert turn.text == "wash #cup" and turn.grounded == RED_CUP


@pytest.mark.parametrize("answer", ["the green one", "give me the red cup", "the left one"])
def test_an_answer_is_still_an_answer(answer):
    manager, cid, _, _ = make([1, 2])
    manager.say(cid, "bring me that")
    turn = manager.say(cid, answer)
    assert turn.note is None and turn.kind is TurnKind.API_CALL
    assert manager.state(cid).original_query == "bring me that"


def test_no_then_a_new_request_while_confirming_is_that_request():
    manager, cid, _, _ = make([1], confirm=True)
    assert manager.say(cid, "bring me that").kind is TurnKind.CONFIRMATION
    turn = manager.say(cid, "no, open the fridge")
    assert turn.note is not None and turn.text == "open fridge"


# ------------------------------------------------------------------ item 6


@pytest.mark.parametrize("text, kind", [("thanks", "thanks"), ("thank you very much, robot", "thanks"),
                                        ("cheers", "thanks"), ("hello", "greeting"),
                                        ("good job", "praise"), ("bye", "farewell")])
def test_small_talk_gets_its_short_reply_and_reaches_no_nlu(text, kind):
    manager, cid, nlu, _ = make([1, 2])
    turn = manager.say(cid, text)
    assert turn.text == prompts.load("dialog")["social"][kind]
    assert nlu.calls == [] and manager.state(cid).state is DialogState.IDLE


def test_small_talk_while_a_question_is_open_keeps_it_open_and_uses_no_round():
    manager, cid, _, _ = make([1, 2])
    manager.say(cid, "bring me that")
    turn = manager.say(cid, "thanks")
    assert turn.text == "You're welcome. Which cup do you mean?"
    conv = manager.state(cid)
    assert conv.state is DialogState.AWAITING_CLARIFICATION and conv.rounds == 0
    assert manager.say(cid, "the green one").grounded == GREEN_CUP


def test_a_greeting_with_a_request_is_a_request():
    manager, cid, _, _ = make([1, 2])
    assert manager.say(cid, "hello, bring me that").text == "Which cup do you mean?"


# ------------------------------------------------------------------ item 5


@pytest.mark.parametrize("text", ["bring me that", "toss this", "clean this thing"])
def test_a_pointing_word_without_a_gesture_asks_to_point(text):
    manager, cid, _, clock = make(None)
    turn = manager.say(cid, text)
    assert turn.kind is TurnKind.QUESTION and "object" not in (turn.api_call or "")
    assert turn.text == prompts.sentence("dialog", "point_please")
    clock.advance(1.0)
    answer = manager.perceive(cid, PointingUpdate(clock(), True, (BOWL,)))
    assert answer is not None and answer.grounded == BOWL
    assert answer.api_call.verb == parse_meaning(MEANINGS[text]).verb


def test_a_named_object_without_a_gesture_is_still_a_plain_call():
    manager, cid, _, _ = make(None)
    assert manager.say(cid, "give me the cup").text == "carry cup"


# ------------------------------------------------------------------ item 3


def test_the_reason_is_set_aside_and_the_request_verb_is_the_one_to_the_robot():
    manager, cid, nlu, _ = make([5])
    turn = manager.say(cid, "pass me the knife, I want to cut the apple")
    assert turn.text == "carry #knife" and turn.grounded == KNIFE
    assert queries(nlu) == ["pass me the knife"]
    parts = [e for e in manager.state(cid).events if e.kind == EventKind.UTTERANCE_PARTS]
    assert parts and parts[0].data["reasons"] == ["I want to cut the apple"]


# ------------------------------------------------------------------ item 2


def test_two_objects_are_two_calls_in_the_order_said():
    manager, cid, _, _ = make([4, 5])
    turn = manager.say(cid, "give me the fork and the knife")
    assert [c.format() for c in turn.calls] == ["carry #fork", "carry #knife"]
    assert turn.before[0].grounded == FORK and turn.grounded == KNIFE
    assert manager.state(cid).queued == []


def test_it_in_the_second_action_names_the_first_object():
    manager, cid, nlu, _ = make([5])
    turn = manager.say(cid, "wash that knife and then put it away")
    assert [c.format() for c in turn.calls] == ["wash #knife", "put #knife"]
    assert queries(nlu)[-1] == "put the knife away"


def test_a_part_that_needs_a_question_sends_the_calls_before_it_and_continues_after():
    manager, cid, _, _ = make([1, 2, 4])
    turn = manager.say(cid, "give me the fork and the cup")
    assert turn.kind is TurnKind.QUESTION and [c.format() for c in turn.calls] == ["carry #fork"]
    answer = manager.say(cid, "the red one")
    assert [c.format() for c in answer.calls] == ["carry #cup"] and answer.grounded == RED_CUP


def test_cancel_drops_the_parts_still_to_do():
    manager, cid, _, _ = make([1, 2, 4])
    manager.say(cid, "give me the cup and the fork")
    manager.say(cid, "cancel")
    assert manager.state(cid).queued == []


# ------------------------------------------------------------------ records


def test_note_earlier_calls_and_queued_parts_survive_json():
    manager, cid, _, _ = make([1, 2, 4])
    manager.say(cid, "give me the fork and the cup")
    conv = manager.state(cid)
    again = ConversationState.from_dict(conv.to_dict())
    assert again.queued == conv.queued and again.turns[-1].before == conv.turns[-1].before
    turn = Turn(TurnKind.INFO, "x", DialogState.IDLE, note="OK.")
    assert Turn.from_dict(turn.to_dict()).note == "OK."


def test_the_same_request_said_again_is_handled_afresh_without_the_note():
    manager, cid, _, clock = make([6])
    first = manager.say(cid, "bring me that cup")
    assert first.kind is TurnKind.QUESTION
    turn = manager.say(cid, "bring me that cup")
    assert turn.note is None and manager.state(cid).rounds == 0


# ------------------------------------------------------------------ item 4


def test_no_gesture_and_one_named_object_in_view_grounds_it():
    manager, cid, _, _ = make(None)
    turn = manager.say(cid, "pass me the knife")
    assert turn.text == "carry knife" and turn.grounded == KNIFE
    assert manager.say(cid, "give me the cup").grounded is None  # two cups: no guess


def test_an_object_the_scene_holds_is_never_said_to_be_unseen():
    manager, cid, _, _ = make([6])
    turn = manager.say(cid, "bring me that cup")
    assert turn.text == prompts.sentence("dialog", "seen_elsewhere", seen="cups", X="cup")


def test_a_provider_that_knows_only_the_pointed_objects_keeps_the_design_responses():
    clock = FakeClock(100.0)
    provider = TimelineProvider((BOWL,), [(0.0, [6])])
    manager = DialogManager(TableNLU(), AttributeClarifier(), provider, clock=clock)
    cid = manager.start()
    assert manager.say(cid, "bring me that cup").text == \
        "I cannot see the cup, but I see a bowl. Please point exactly to the cup."


def test_the_chat_shows_the_note_and_every_call_of_a_reply_in_order():
    from rich.console import Console

    from dialog_agent.chat.render import turn_view

    manager, cid, _, _ = make([4, 5])
    manager.say(cid, "bring me that")  # "Please point exactly ..." is open
    turn = manager.say(cid, "give me the fork and the knife")
    console = Console(record=True, width=100)
    console.print(turn_view(turn))
    shown = console.export_text()
    assert shown.index(turn.note) < shown.index("carry #fork") < shown.index("carry #knife")


def test_a_part_that_fails_says_which_parts_are_left_undone():
    manager, cid, _, _ = make([4, 5])
    turn = manager.say(cid, "give me the spoon and the fork")  # the NLU knows no spoon
    assert turn.malformed and '"give me the fork"' in turn.text
    assert manager.state(cid).queued == []


def test_a_list_of_three_objects_is_three_calls():
    manager, cid, _, _ = make(None)
    turn = manager.say(cid, "give me the fork, the knife and the cup")
    assert [c.format() for c in turn.calls] == ["carry fork", "carry knife", "carry cup"]


def test_another_verb_or_another_kind_of_object_is_a_new_request():
    manager, cid, _, _ = make([1, 2])
    manager.say(cid, "throw that apple in the bin")  # "I only see cups. ..."
    assert manager.say(cid, "bring me that").note is not None  # another verb
    manager.say(cid, "bring me the apple")
    turn = manager.say(cid, "bring me those cups")  # same verb, another kind
    assert turn.note is not None and turn.text == "I see multiple cups. Which cup do you mean?"


def test_it_is_the_very_object_the_previous_call_acted_on():
    manager, cid, _, _ = make([1, 2])
    turn = manager.say(cid, "wash the green cup and then put it away")
    assert [c.format() for c in turn.calls] == ["wash #cup", "put #cup"]
    assert turn.before[0].grounded == GREEN_CUP and turn.grounded == GREEN_CUP


def test_asked_to_point_the_user_may_name_the_one_object_instead():
    manager, cid, _, _ = make(None)
    manager.say(cid, "bring me that")
    turn = manager.say(cid, "the knife")
    assert turn.text == "carry #knife" and turn.grounded == KNIFE


def test_words_that_name_several_objects_in_view_ask_to_point_again():
    manager, cid, _, _ = make(None)
    manager.say(cid, "bring me that")
    turn = manager.say(cid, "the cup")
    assert turn.text == prompts.sentence("dialog", "point_please")
    assert manager.state(cid).rounds == 1


def test_the_chat_state_shows_the_parts_still_to_do():
    from rich.console import Console

    from dialog_agent.chat.render import state_view

    manager, cid, _, _ = make([1, 2, 4])
    manager.say(cid, "give me the cup and the fork")  # "Which cup ...?" first
    console = Console(record=True, width=120)
    console.print(state_view(cid, manager.state(cid)))
    assert "give me the fork" in console.export_text()
