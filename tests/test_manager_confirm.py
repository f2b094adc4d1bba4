"""Confirmation mode (pick-and-place literature): "Do you mean the red cup?" before a
grounded call; "yes" executes it, "no" moves to the next most likely candidate."""
import prompts
from dialog_agent.dialog.manager import DialogManager, DialogState
from dialog_agent.perception.base import PointingUpdate
from dialog_agent.perception.timeline import TimelineProvider
from dialog_fakes import FakeClock, FakeNLU, WordClarifier, entry

RED_CUP = entry(1, "cup", "red", score=0.6, x=0)
GREEN_CUP = entry(2, "cup", "green", score=0.9, x=100)
APPLE = entry(3, "apple", "red", score=0.8, x=200)
BOTTLE = entry(4, "bottle", None, score=0.5, x=300)


def make(pointed, **options):
    clock = FakeClock(50.0)
    provider = TimelineProvider((RED_CUP, GREEN_CUP, APPLE, BOTTLE), [(0.0, pointed)])
    nlu = FakeNLU()
    manager = DialogManager(nlu, WordClarifier(), provider, clock=clock, confirm=True, **options)
    return manager, nlu, clock


def confirm_text(name):
    return prompts.sentence("dialog", "confirm_question", object=name, the_object=f"the {name}")


def test_grounded_call_waits_for_yes():
    manager, nlu, _ = make([3])
    cid = manager.start()
    turn = manager.say(cid, "bring me this apple")
    assert turn.kind == "confirmation"
    assert turn.text == confirm_text("red apple") == "Do you mean the red apple?"
    assert turn.api_call is None  # nothing to execute yet
    assert turn.grounded.id == 3
    assert manager.state(cid).state is DialogState.AWAITING_CONFIRMATION
    done = manager.say(cid, "Yes, please.")
    assert (done.kind, done.text, done.grounded.id) == ("api_call", "carry #apple", 3)
    assert done.state is DialogState.RESOLVED


def test_no_moves_to_the_next_most_likely_candidate_by_score():
    manager, nlu, _ = make([1, 2, 4])  # red cup 0.6, green cup 0.9, bottle 0.5
    cid = manager.start()
    manager.say(cid, "bring me that cup")  # two cups -> question
    first = manager.say(cid, "the red one")
    assert first.kind == "confirmation" and first.grounded.id == 1
    second = manager.say(cid, "no")
    # The next candidate the query fits: the green cup (the bottle is not a cup).
    assert second.kind == "confirmation"
    assert second.text == confirm_text("green cup")
    assert second.grounded.id == 2
    done = manager.say(cid, "yes")
    assert (done.kind, done.grounded.id, done.text) == ("api_call", 2, "carry #cup")


def test_no_to_a_generic_reference_tries_every_candidate_in_score_order():
    manager, nlu, _ = make([1, 4])  # red cup 0.6, bottle 0.5: "this" fits both
    cid = manager.start()
    manager.say(cid, "bring me this")  # point or describe
    turn = manager.say(cid, "the bottle")
    assert turn.kind == "confirmation" and turn.grounded.id == 4
    turn = manager.say(cid, "nope")
    assert turn.kind == "confirmation" and turn.grounded.id == 1
    turn = manager.say(cid, "no")
    assert turn.kind == "gave_up"
    assert turn.text == prompts.sentence("dialog", "confirm_exhausted")
    assert manager.state(cid).state is DialogState.GAVE_UP


def test_no_when_no_other_candidate_fits_gives_up():
    manager, nlu, _ = make([3, 1])  # apple + red cup; "this apple" fits only the apple
    cid = manager.start()
    turn = manager.say(cid, "bring me this apple")
    assert turn.kind == "confirmation" and turn.grounded.id == 3
    turn = manager.say(cid, "no")
    assert turn.kind == "gave_up"
    assert nlu.calls[-1] == "yes | cup | bring me this apple"


def test_no_with_a_description_filters_the_remaining_candidates():
    manager, nlu, _ = make([2, 1, 3])  # green cup 0.9 first by score
    cid = manager.start()
    manager.say(cid, "bring me this")
    turn = manager.say(cid, "the cup")  # both cups stay -> "Which cup do you mean?"
    assert turn.kind == "question"
    turn = manager.say(cid, "the green cup")
    assert turn.kind == "confirmation" and turn.grounded.id == 2
    turn = manager.say(cid, "no, the red one")
    # The red ones left are the red cup (0.6) and the apple (0.8): the apple is more likely.
    assert turn.kind == "confirmation" and turn.grounded.id == 3
    assert manager.say(cid, "no").grounded.id == 1


def test_unclear_answer_asks_again():
    manager, nlu, _ = make([3])
    cid = manager.start()
    manager.say(cid, "bring me this apple")
    calls = len(nlu.calls)
    turn = manager.say(cid, "hmm, maybe")
    assert turn.kind == "confirmation"
    assert turn.text == prompts.sentence("dialog", "confirm_unclear", object="red apple",
                                         the_object="the red apple")
    assert len(nlu.calls) == calls
    assert manager.state(cid).state is DialogState.AWAITING_CONFIRMATION


def test_pointing_again_during_confirmation_replaces_the_candidate():
    manager, nlu, clock = make([3, 1])
    cid = manager.start()
    manager.say(cid, "bring me this")  # apple + cup -> question
    manager.say(cid, "the cup")
    assert manager.state(cid).pending.candidate.id == 1
    update = PointingUpdate(at=clock.now + 1.0, pointing=True, candidates=(APPLE,))
    turn = manager.perceive(cid, update)
    assert turn is not None and turn.kind == "confirmation" and turn.grounded.id == 3


def test_calls_without_grounding_are_not_confirmed():
    manager, nlu, _ = make([])
    cid = manager.start()
    turn = manager.say(cid, "open the fridge")
    assert turn.kind == "api_call" and turn.text == "open fridge"
