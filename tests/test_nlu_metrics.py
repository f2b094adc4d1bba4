"""Table 4 metrics: what counts as correct, what each denominator holds, malformed outputs."""
import pytest

from training.metrics import complete_match, score, target_parts

LIST = "I only see a cup, a bowl and forks. Please point exactly to the apple."
LIST_REORDERED = "I only see forks, a bowl and a cup. Please point exactly to the apple."


def test_counted_list_order_is_ignored_but_its_content_is_not():
    assert target_parts(LIST) == target_parts(LIST_REORDERED)
    assert target_parts(LIST) != target_parts("I only see a cup and forks. Please point exactly to the apple.")
    assert complete_match([LIST], [LIST_REORDERED]) == 100.0


def test_action_is_the_verb_or_the_response_and_objects_are_the_slots():
    parts = target_parts("pour milk, #bowl")
    assert (parts.action, parts.objects, parts.is_call) == ("pour", ("milk", "#bowl"), True)
    parts = target_parts("I cannot see the cup, but I see an apple. Please point exactly to the cup.")
    assert parts.action == "cannot_see_hint_but_one" and parts.objects == ("cup", "an apple")
    assert target_parts("Which knife do you mean?").objects == ("knife",)


def test_object_accuracy_counts_only_samples_that_have_the_object():
    sources = ["no |  | pour the milk into the bowl", "no |  | wash the cup", "yes | cup, bowl | take this"]
    gold = ["pour milk, bowl", "wash cup", "Please point exactly to the object you refer to or describe it."]
    pred = ["pour milk, cup", "wash cup", "Please point exactly to the object you refer to or describe it."]
    report = score(sources, gold, pred).as_dict()["subsets"]
    assert report["all"]["complete"] == pytest.approx(200 / 3)
    assert report["all"]["action"] == 100.0
    assert report["all"]["counted"]["obj1"] == 2 and report["all"]["obj1"] == 100.0
    assert report["all"]["counted"]["obj2"] == 1 and report["all"]["obj2"] == 0.0
    assert report["pointing no"]["n"] == 2 and report["clarification"]["n"] == 1
    assert report["clarification"]["obj1"] is None


def test_malformed_predictions_are_wrong_everywhere_and_counted():
    report = score(["no |  | open the fridge"] * 3, ["open fridge"] * 3, ["open fridge", "", "opne fridge"])
    assert report.malformed == 2
    assert report.as_dict()["subsets"]["all"]["action"] == pytest.approx(100 / 3)


def test_a_response_is_not_an_api_call_with_the_same_action_name():
    report = score(["yes | cup, cup | take it"], ["Which cup do you mean?"], ["take #cup"])
    assert report.as_dict()["subsets"]["all"]["action"] == 0.0


def test_a_list_with_the_serial_comma_has_the_same_items():
    """The paper's references write lists of three or more as "a, b, and c"; ours as "a, b
    and c". Both are the same multiset of candidates ("and" is no part of an item)."""
    serial = "I only see a cup, a bowl, and forks. Please point exactly to the apple."
    assert target_parts(serial) == target_parts(LIST)
    assert target_parts(serial).objects[0] == ("a bowl", "a cup", "forks")
    assert complete_match([serial], [LIST_REORDERED]) == 100.0
