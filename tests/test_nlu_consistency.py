"""Picking among beam hypotheses by how they fit the words (order, deixis, reference, content,
whole phrase), and mending a hypothesis that copied only part of a noun phrase."""

import pytest

from dialog_agent.nlu.consistency import misfit, whole_phrases
from dialog_agent.nlu_io import parse_meaning


@pytest.mark.parametrize("meaning, utterance, rule", [
    ("insert bowl, oatmeal", "please put the oatmeal into the bowl", "order"),
    ("insert oatmeal, bowl", "please put the oatmeal into the bowl", None),
    ("insert bottle, #", "put that bottle in the fridge", "order"),  # "that" came first
    ("insert #apple, bowl", "put the apple in that bowl", "deixis"),
    ("insert #bottle, fridge", "put that bottle in the fridge", None),
    ("carry #, cup", "bring that cup to the kitchen", "deixis"),
    ("put knife, #spoon", "could you quickly put the knife on that spoon?", None),
    ("carry banana, #", "bring the banana to the kitchen", "reference"),
    ("carry #banana, kitchen", "bring the banana to the kitchen", None),
    ("put #", "put down the drink", None),  # a category word refers to the pointed object
    ("carry #", "what I'm pointing at, bring it", None),
    ("put please", "can you please put tarragon", "content"),
    ("take up", "pick it up", "content"),
    ("put #, on", "put that on the charger", "content"),
    ("water #water", "could you water that", "content"),
    ("water #", "could you water that", None),
    ("carry #, kitchen", "bring this to the kitchen", None),
    ("cut knife, #", "cut this with the knife", "order"),  # a bare # is where "this" was said
    ("cut #, knife", "cut this with the knife", None),
    ("put knife, #", "put the knife on that", None),
    ("put lid, container lid", "lay some lid on the container lid!", None),  # same word twice
    ("carry #hair, living room", "bring the hair dryer into the living room", "partial"),
    ("carry #hair dryer, living room", "bring the hair dryer into the living room", None),
    ("put mitt, oven", "okay, just put the oven mitt on the oven.", "partial"),
    ("put oven mitt, oven", "okay, just put the oven mitt on the oven.", None),
    ("open cooker", "open up slow cooker.", "partial"),
    ("open bag", "open up the toast bread bag, please.", "partial"),  # two modifiers
    ("open bread bag", "open up the toast bread bag, please.", "partial"),
    ("pour sauce, #", "do me a favour and pour sauce over this", None),  # "and" ends a phrase
    ("cut broccoli", "i would like you to cut broccoli", None),  # "cut" is the verb, no modifier
    ("wash #knife", "clean this knife, it's dirty", None),  # a comma ends the phrase
    ("throw #banana", "throw the banana away", None),
    ("put #remote, tv", "put the remote next to the tv", None),
    ("carry #teddy bear", "next, carry that teddy bear over to the dishwasher.", "dropped"),
    ("carry #teddy bear, dishwasher", "next, carry that teddy bear over to the dishwasher.", None),
    ("move #", "move this a bit to the left", None),  # a direction is no argument
    ("turn-on #", "now turn on this plant!", None),
    ("eat #", "i want to eat that", None),
    ("search find", "find my keys", "not a thing"),  # an article follows: "find" is the verb
    ("search keys", "find my keys", None),
    ("carry water", "water the plants", "not a thing"),
    ("put book", "if you could put the book that would be great", None),  # "that" opens a clause
    ("throw #empty", "throw that away, it's empty", "not a thing"),  # says what it is
    ("move #, left", "move this a bit to the left", "content"),  # a direction is no thing
    ("cut #sandwich, half", "cut the sandwich in half", "content"),
    ("wash side", "wash the side for me", None),  # the side of a pan is a thing
    ("insert box, hall", "place the box in the hall", "room"),  # nothing is inserted into a room
    ("put box, hall", "place the box in the hall", None),
    ("insert box, bin", "place the box in the bin", None),
    ("carry glass", "bring me a glass of water", "partial"),  # "of water" is part of the phrase
    ("carry glass of water", "bring me a glass of water", None),
    ("carry cup of coffee, coffee", "bring me a cup of coffee", "overlap"),
    ("put lid, container lid", "put the lid on the container lid", None),  # "the lid" stands apart
])
def test_misfit_names_the_rule_a_meaning_breaks(meaning, utterance, rule):
    assert misfit(parse_meaning(meaning), utterance) == rule


@pytest.mark.parametrize("meaning, utterance, mended", [
    ("carry lid, hallway", "carry the pot lid to the hallway please", "carry pot lid, hallway"),
    ("open bag", "Open up the toast bread bag, please.", "open toast bread bag"),
    ("adjust flame", "Adjust the flame intensity, please.", "adjust flame intensity"),
    ("carry soy milk", "my soy milk carton, please, would you.", "carry soy milk carton"),
    ("carry #hair, kitchen", "bring the hair dryer to the kitchen", "carry #hair dryer, kitchen"),
    ("carry slow, pot", "bring a pot to the slow cooker", "carry slow cooker, pot"),  # still misfits: order
    ("carry cup", "i would like a cup of coffee, bring me one", "carry cup of coffee"),
    ("put the", "please put the muffin now!", "put muffin"),  # only the article was copied
    ("open my", "would you open up my tabasco?", "open tabasco"),
    ("wash for", "wash the side for me", None),  # "for" is no noun: nothing to grow
    ("carry pot lid, hallway", "carry the pot lid to the hallway please", None),  # nothing cut short
    ("squeeze juice", "squeeze lemon juice", None),  # no opening word: "squeeze" may be the verb
    ("put lid, oven", "put the lid on the oven lid", "put lid, oven lid"),  # "the lid" is whole already
    ("carry lid", "bring the pot lid or the pan lid", None),  # which one was meant is not ours to guess
])
def test_a_cut_short_argument_grows_to_the_whole_phrase(meaning, utterance, mended):
    grown = whole_phrases(parse_meaning(meaning), utterance)
    assert (grown.format() if grown else None) == mended


def test_the_meaning_is_checked_as_decide_read_it():
    """"pour #wine, glass" for "pour some wine into this glass" while pointing at a wine
    glass: `decide` grounds the glass (wine is no candidate), and read that way it fits."""
    from dialog_agent.decision import decide
    from dialog_agent.lexicon import resolve_hint

    call = parse_meaning("pour #wine, glass")
    assert misfit(call, "pour some wine into this glass") == "deixis"
    decision = decide(True, ["wine glass"], call, resolve_hint)
    assert decision.text == "pour wine, #wine glass"
    assert decision.read_as.format() == "pour wine, #glass"
    assert misfit(decision.read_as, "pour some wine into this glass") is None
    clarified = decide(True, ["bowl", "bowl"], parse_meaning("insert #apple, bowl"), resolve_hint)
    assert clarified.response_key == "multiple_hint"
    assert clarified.read_as.format() == "insert apple, #bowl"


def test_the_nlu_takes_the_best_hypothesis_that_fits(tmp_path):
    from test_nlu_end_to_end import TINY  # noqa: F401  (same tiny recipe)
    from nlu_tiny_data import write_tiny_dataset

    from cli.main import main
    from dialog_agent.nlu.loading import load_nlu

    data = write_tiny_dataset(tmp_path / "data")
    out = tmp_path / "model"
    assert main(["train", "--data", str(data), "--out", str(out), "--max-steps", "2", *TINY]) == 0
    nlu = load_nlu(out)
    source = "yes | bottle | put that bottle in the fridge"
    beam = ["insert bottle, #", "insert #bottle, fridge"]
    picked = nlu._render(source, beam)
    assert (picked.text, picked.rank) == ("insert #bottle, fridge", 1)
    nothing_fits = nlu._render(source, ["insert bottle, #", "insert fridge, #bottle"])
    assert (nothing_fits.text, nothing_fits.rank) == ("insert bottle, #bottle", 0)  # best that parses
    nlu.fit_checks = False
    assert nlu._render(source, beam).rank == 0


def test_the_nlu_mends_a_cut_short_hypothesis_before_taking_a_worse_one(tmp_path):
    """The top hypothesis copied "lid" of "the pot lid": the mended "carry pot lid, hallway"
    is used (rank 0, the original kept in `mended_from`), not the lower one that drops the
    hallway; when mending cannot make it fit, the next hypothesis that fits is used."""
    from test_nlu_end_to_end import TINY  # noqa: F401  (same tiny recipe)
    from nlu_tiny_data import write_tiny_dataset

    from cli.main import main
    from dialog_agent.nlu.loading import load_nlu

    data = write_tiny_dataset(tmp_path / "data")
    out = tmp_path / "model"
    assert main(["train", "--data", str(data), "--out", str(out), "--max-steps", "2", *TINY]) == 0
    nlu = load_nlu(out)
    source = "no | cup | carry the pot lid to the hallway please"
    picked = nlu._render(source, ["carry lid, hallway", "carry pot lid"])
    assert (picked.text, picked.rank, picked.mended_from) == ("carry pot lid, hallway", 0, "carry lid, hallway")
    assert picked.meaning.format() == "carry pot lid, hallway"
    unmendable = nlu._render("no | | bring a pot to the slow cooker", ["carry slow, pot", "carry pot, slow cooker"])
    assert (unmendable.text, unmendable.rank, unmendable.mended_from) == ("carry pot, slow cooker", 1, None)
    nlu.fit_checks = False
    assert nlu._render(source, ["carry lid, hallway"]).text == "carry lid, hallway"


def test_a_fit_margin_lets_the_checks_overrule_only_an_unsure_model_and_mending_can_be_off(tmp_path):
    """With `fit_margin`, a lower hypothesis that fits replaces a misfitting best one only
    while its beam score is close; with `mend_phrases` off a cut-short argument stays as the
    model wrote it (the pointer decoder's ranking, see nlu.minilm.model.POINTER_RANKING)."""
    from test_nlu_end_to_end import TINY  # noqa: F401  (same tiny recipe)
    from nlu_tiny_data import write_tiny_dataset

    from cli.main import main
    from dialog_agent.nlu.beam import ScoredText
    from dialog_agent.nlu.loading import load_nlu

    data = write_tiny_dataset(tmp_path / "data")
    out = tmp_path / "model"
    assert main(["train", "--data", str(data), "--out", str(out), "--max-steps", "2", *TINY]) == 0
    nlu = load_nlu(out)
    assert (nlu.fit_margin, nlu.mend_phrases) == (None, True)  # a T5 card names neither: any hypothesis
    source = "yes | bottle | put that bottle in the fridge"
    close = [ScoredText("insert bottle, #", -0.2), ScoredText("insert #bottle, fridge", -0.9)]
    far = [ScoredText("insert bottle, #", -0.2), ScoredText("insert #bottle, fridge", -1.5)]
    assert nlu._render(source, far).rank == 1  # no margin: the checks pick
    nlu.fit_margin = 1.0
    assert (nlu._render(source, close).text, nlu._render(source, close).rank) == ("insert #bottle, fridge", 1)
    kept = nlu._render(source, far)
    assert kept.rank == 0 and kept.misfit is not None  # the model was sure: its best one stands, flagged
    nlu.mend_phrases = False
    lid = nlu._render("no | cup | carry the pot lid to the hallway please", ["carry lid, hallway", "carry pot lid"])
    assert (lid.text, lid.mended_from) == ("carry lid, hallway", None)


def test_a_card_with_a_bad_ranking_option_is_a_one_line_error():
    import pytest

    from dialog_agent.nlu.errors import CheckpointError
    from dialog_agent.nlu.ranking import ranking_options

    assert ranking_options({"fit_margin": 2, "mend_phrases": False}) == (2.0, False)
    assert ranking_options({}, 1.0, False) == (1.0, False)
    for card, word in [({"fit_margin": -1}, "fit_margin"), ({"fit_margin": "1"}, "fit_margin"),
                       ({"fit_margin": True}, "fit_margin"), ({"mend_phrases": "no"}, "mend_phrases")]:
        with pytest.raises(CheckpointError, match=word):
            ranking_options(card)
