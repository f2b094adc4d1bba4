"""Voting over the hold phase: majority and k-of-n temporal consensus with a confidence gate."""
import pytest

from dialog_agent.perception.video.voting import ConsensusConfig, TemporalConsensus, majority


def test_majority_keeps_objects_met_in_more_than_half_of_the_frames():
    frames = [[1, 2], [1], [1, 3], [2, 1], [3]]
    assert majority(frames) == [1]  # 1: 4/5; 2: 2/5; 3: 2/5
    assert majority([[1, 2], [1, 2], [2], [1]]) == [1, 2]  # a tie keeps the order first met


def test_majority_excludes_exact_halves_and_orders_by_count():
    assert majority([[1], [2]]) == []
    assert majority([[2, 1], [2, 1], [2], [1, 2], [3]]) == [2, 1]  # 2: 4/5, 1: 3/5
    assert majority([]) == []
    assert majority([[], [], [5]]) == []


def test_majority_counts_an_object_once_per_frame():
    assert majority([[1, 1, 1], [], []]) == []


def test_consensus_needs_k_of_the_last_n_frames():
    vote = TemporalConsensus(ConsensusConfig(k=4, n=5, min_confidence=0.5))
    assert [vote.push("a", 0.9) for _ in range(3)] == [None, None, None]
    assert vote.push("a", 0.9) == "a"


def test_consensus_window_slides():
    vote = TemporalConsensus(ConsensusConfig(k=4, n=5, min_confidence=0.5))
    for answer in ("a", "a", "a", "a"):
        vote.push(answer, 0.9)
    assert vote.push("b", 0.9) == "a"  # a a a a b
    assert vote.push("b", 0.9) is None  # a a a b b
    vote.push("b", 0.9)
    assert vote.push("b", 0.9) == "b"  # a b b b b


def test_frames_below_the_confidence_threshold_do_not_vote():
    vote = TemporalConsensus(ConsensusConfig(k=4, n=5, min_confidence=0.5))
    results = [vote.push(a, c) for a, c in (("a", 0.9), ("a", 0.9), ("b", 0.2), ("b", 0.3), ("a", 0.9))]
    assert results == [None] * 5  # only 3 a's voted; the unsure b's are not counted for b either
    vote.reset()
    results = [vote.push(a, c) for a, c in (("a", 0.9), ("a", 0.9), ("b", 0.2), ("a", 0.9), ("a", 0.9))]
    assert results[-1] == "a"


def test_consensus_rejects_impossible_settings():
    with pytest.raises(ValueError):
        TemporalConsensus(ConsensusConfig(k=6, n=5))
    with pytest.raises(ValueError):
        TemporalConsensus(ConsensusConfig(k=0, n=5))
