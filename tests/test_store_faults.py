"""The store under faults, with real chat processes (tools/faults/store_faults.py): no turn the
user saw is lost, and every failure is told on the turn it happens."""
from __future__ import annotations

import random

import pytest

from tools.faults.store_faults import corrupted, kill_mid_turn, lock_before_start, lock_held, two_writers


def test_kill_9_in_the_middle_of_turns_loses_no_shown_turn(tmp_path):
    rng = random.Random(14)
    for round_ in range(2):
        folder = tmp_path / str(round_)
        folder.mkdir()
        result = kill_mid_turn(folder, rng)
        assert result["lost"] == 0, result
        assert result["extra_saved"] <= 1, result  # at most the turn in flight


def test_a_lock_held_by_another_process_is_told_and_saved_when_it_frees(tmp_path):
    result = lock_held(tmp_path, quit_at_end=False)
    assert result["told_not_saved"] == 2  # one message per locked turn
    assert result["recovered"] == 1
    assert result["stored"] == result["shown"] == 4 and result["lost"] == 0


def test_quitting_while_locked_writes_the_turns_to_a_file_and_fails(tmp_path):
    result = lock_held(tmp_path, quit_at_end=True)
    assert result["exit_code"] == 1
    assert result["rescued"] == result["shown"] == 5 and result["lost"] == 0


def test_a_lock_held_before_start_is_named(tmp_path):
    result = lock_before_start(tmp_path)
    assert result["exit_code"] == 2
    assert "locked by another program" in result["message"]
    assert "not a conversation store" not in result["message"]


def test_a_store_corrupted_mid_chat_is_told_and_nothing_is_lost(tmp_path):
    result = corrupted(tmp_path)
    assert result["told_not_saved"] == 2 and result["exit_code"] == 1
    assert result["rescued"] == result["shown"] == 3 and result["lost"] == 0


@pytest.mark.parametrize("kind", ["sqlite", "postgresql"])
def test_two_chats_on_one_conversation_never_overwrite_each_other(tmp_path, request, kind):
    url = request.getfixturevalue("postgres_url") if kind == "postgresql" else None
    result = two_writers(tmp_path, url)
    assert result["refused"] == 1 and result["exit_a"] == 1 and result["exit_b"] == 0
    assert result["stored"] == 3  # A's first turn and B's two
    assert result["rescued_from_a"] == 2 and result["lost"] == 0
