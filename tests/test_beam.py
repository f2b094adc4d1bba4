"""The beam-step bookkeeping both decoders share (dialog_agent/nlu/beam.py)."""
from dialog_agent.nlu.beam import NEG_INF, next_beams

END, FILL = 1, 0


def test_an_end_among_the_best_k_finishes_and_the_rest_continue():
    # one input row, k=2, width 5: candidates (beam*5 + token), best first
    step = next_beams([[-0.1, -0.3, -0.5, -0.9]], [[1, 7, 3, 6]], width=5, k=2, end_token=END,
                      fill_token=FILL, open_rows=[True])
    assert step.ended == [(0, 0, -0.1)]  # beam 0 wrote END
    assert (step.rows, step.tokens, step.scores) == ([1, 0], [2, 3], [-0.3, -0.5])


def test_an_end_below_the_best_k_does_not_finish():
    step = next_beams([[-0.1, -0.2, -0.4, -0.5]], [[2, 3, 1, 4]], width=5, k=2, end_token=END,
                      fill_token=FILL, open_rows=[True])
    assert step.ended == [] and step.tokens == [2, 3]


def test_a_row_with_fewer_live_candidates_and_a_closed_row_get_dead_beams():
    step = next_beams([[-0.1, NEG_INF, NEG_INF, NEG_INF], [-0.2, -0.3, -0.4, -0.6]],
                      [[2, 1, 6, 8], [1, 2, 3, 4]], width=5, k=2, end_token=END, fill_token=FILL,
                      open_rows=[True, False])
    assert step.ended == []  # a dead END finishes nothing, and a closed row finishes nothing
    assert step.scores[0] == -0.1 and step.scores[1:] == [NEG_INF, NEG_INF, NEG_INF]
    assert len(step.rows) == len(step.tokens) == 4 and all(r in (2, 3) for r in step.rows[2:])
