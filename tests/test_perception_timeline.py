"""The scripted timeline: updates come out at their times, newest first, each once."""
import pytest

from dialog_agent.perception.base import PointingUpdate
from dialog_agent.perception.timeline import TimelineProvider
from dialog_agent.scenes import demo_scene_path
from dialog_fakes import entry

OBJECTS = (entry(1, "cup", "red"), entry(2, "cup", "green"), entry(3, "apple"))


def test_events_come_out_at_or_after_their_time_once():
    provider = TimelineProvider(OBJECTS, [(1.0, [1, 2]), (4.0, [2])])
    assert provider.poll(0.5) is None
    first = provider.poll(1.0)
    assert first.at == 1.0 and [c.id for c in first.candidates] == [1, 2]
    assert first.candidates[0].last_seen == 1.0
    assert provider.poll(3.9) is None
    assert [c.id for c in provider.poll(10.0).candidates] == [2]
    assert provider.poll(11.0) is None


def test_the_newest_due_event_supersedes_older_ones():
    provider = TimelineProvider(OBJECTS, [(3.0, [3]), (1.0, [1]), (2.0, [2])])  # any order
    newest = provider.poll(2.5)
    assert [c.id for c in newest.candidates] == [2]
    assert [e.at for e in provider.pending()] == [3.0]


def test_pointing_flag_defaults_and_overrides():
    provider = TimelineProvider(OBJECTS, [(1.0, []), (2.0, [], True)])
    assert provider.poll(1.0).pointing is False
    assert provider.poll(2.0).pointing is True
    provider.add(PointingUpdate(at=5.0, pointing=True, candidates=(OBJECTS[0],)))
    assert provider.poll(5.0).candidates == (OBJECTS[0],)


def test_unknown_ids_and_events_in_the_past_are_errors():
    with pytest.raises(ValueError, match=r"no object with id 9 \(valid ids: 1, 2, 3\)"):
        TimelineProvider(OBJECTS, [(1.0, [9])])
    provider = TimelineProvider(OBJECTS, [(5.0, [1])])
    provider.poll(5.0)
    with pytest.raises(ValueError, match="earlier than an update already reported"):
        provider.add(4.0, [2])


def test_from_scene_starts_with_the_scene_pointing():
    provider = TimelineProvider.from_scene(demo_scene_path("two_cups"), [(2.0, [2])])
    initial = provider.poll(0.0)
    assert initial.pointing and [c.id for c in initial.candidates] == [1, 2]
    assert provider.image_path().endswith("two_cups.png")
    assert [c.id for c in provider.poll(2.0).candidates] == [2]
    assert {e.label for e in provider.objects()} == {"cup"}
