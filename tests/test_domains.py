"""The domain file: the shipped kitchen is today's kitchen, and a hand-written domain file
with a mistake is refused with one line naming the file, the line and the field."""
from __future__ import annotations

from pathlib import Path

import pytest

from dialog_agent.domains import DomainError, kitchen_domain, load_domain, shipped_domains
from dialog_agent.lexicon import Lexicon

TINY = Path(__file__).resolve().parent / "data" / "tiny_domain" / "domain.yaml"
GOOD = """\
domain: shop
skills:
  carry: {say: [give, hand], second: [person]}
  scan: {say: [scan, read the barcode of]}
objects:
  can: {synonyms: [tin]}
  box: {container: true}
activities: [scan the can, give the box]
"""


def write(tmp_path: Path, text: str, name: str = "domain.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def refused(path: Path) -> str:
    with pytest.raises(DomainError) as caught:
        load_domain(path)
    message = str(caught.value)
    assert "\n" not in message and "Traceback" not in message
    return message


def test_the_kitchen_ships_its_skills_objects_and_rooms():
    kitchen = kitchen_domain()
    assert "kitchen" in shipped_domains()
    assert len(kitchen.skills) == 97 and {"carry", "turn-on", "insert"} <= kitchen.verbs
    assert kitchen.labels[:3] == ("person", "bicycle", "car") and len(kitchen.labels) == 80
    assert kitchen.skill("take").say[:2] == ("take", "grab")
    assert "living room" in kitchen.places
    assert kitchen.activities.epic_dir is not None and (kitchen.activities.epic_dir / "verb_classes.csv").is_file()
    assert kitchen.lexicon.resolve_hint("red mug") == "cup"
    assert kitchen.lexicon.group_words["fruit"] == frozenset({"apple", "banana", "orange"})


def test_a_tiny_domain_loads_with_its_activities_split_and_responses():
    tiny = load_domain(TINY)
    assert tiny.name == "tiny" and tiny.verbs == {"carry", "charge", "recycle"}
    assert tiny.skill("carry").second == ("person", "place")
    assert tiny.skill("charge").say == ("charge", "recharge", "plug in")
    assert len(tiny.activities.phrases["train"]) == 16 and len(tiny.activities.phrases["validation"]) == 4
    assert tiny.sentence("which_one_class", A="lamp") == "Which of the lamps do you mean?"
    assert tiny.sentence("which_one_class", A="lamp") != kitchen_domain().sentence("which_one_class", A="lamp")
    assert tiny.lexicon.resolve_hint("desk lamp") == "lamp" and tiny.lexicon.resolve_hint("mug") is None
    assert tiny.lexicon.group_words["gadgets"] == frozenset({"stapler", "lamp", "phone"})
    assert load_domain(TINY) is tiny  # an unchanged file is read once
    assert tiny.files[-1].name == "activities.txt" and len(tiny.sha256) == 64


def test_a_good_file_loads_and_a_domain_is_handed_back_as_it_is(tmp_path):
    shop = load_domain(write(tmp_path, GOOD))
    assert load_domain(shop) is shop and shop.activities.phrases["train"] == ("scan the can", "give the box")
    assert load_domain(tmp_path).name == "shop"  # a folder holding domain.yaml


def test_a_bad_skill_is_named_with_its_line(tmp_path):
    path = write(tmp_path, GOOD.replace("second: [person]", "second: [planet]"))
    message = refused(path)
    assert message.startswith(f"{path}:3: skills.carry.second")
    assert "place, container, person, instrument" in message
    path = write(tmp_path, GOOD.replace("  scan:", "  Scan It:"))
    assert refused(path).startswith(f"{path}:4: skills.'Scan It': a skill name is an API verb")


def test_an_unknown_key_is_named(tmp_path):
    path = write(tmp_path, GOOD.replace("can: {synonyms: [tin]}", "can: {synonym: [tin]}"))
    message = refused(path)
    assert message.startswith(f"{path}:6: objects.can.synonym: unknown field; expected one of synonyms")
    path = write(tmp_path, "skils: {}\n" + GOOD)
    assert refused(path).startswith(f"{path}:1: skils: unknown field")


def test_a_label_listed_twice_is_refused(tmp_path):
    path = write(tmp_path, GOOD.replace("  box: {container: true}", "  box: {container: true}\n  can: {}"))
    assert "duplicate key" in refused(path) and refused(path).startswith(f"{path}:")
    path = write(tmp_path, GOOD.replace("box: {container: true}", "box: {synonyms: [tin]}"))
    message = refused(path)
    assert message.startswith(f"{path}:7: objects.box.synonyms[0]: 'tin' is listed under 'can' too")
    path = write(tmp_path, GOOD.replace("box: {container: true}", "box: {synonyms: [can]}"))
    assert "'can' is the label of another object" in refused(path)


def test_bad_yaml_is_one_line_with_its_line(tmp_path):
    path = write(tmp_path, GOOD.replace("  scan: {say: [scan, read the barcode of]}", "  scan: {say: [scan"))
    message = refused(path)
    assert message.startswith(f"{path}:") and "not valid YAML" in message


def test_a_missing_activities_file_is_named(tmp_path):
    path = write(tmp_path, GOOD.replace("activities: [scan the can, give the box]", "activities: things.txt"))
    message = refused(path)
    assert message.startswith(f"{path}:8: activities: no file 'things.txt' beside the domain file")


def test_bad_activities_responses_and_missing_keys(tmp_path):
    write(tmp_path, "scan the can\nGive The Box!\n", "acts.txt")
    path = write(tmp_path, GOOD.replace("activities: [scan the can, give the box]", "activities: acts.txt"))
    assert refused(path).startswith(f"{tmp_path / 'acts.txt'}:2: expected a \"verb noun\" phrase")
    path = write(tmp_path, GOOD + "responses: {which_one: 'Which?'}\n")
    assert refused(path).startswith(f"{path}:9: responses.which_one: unknown response; expected one of")
    path = write(tmp_path, GOOD + "responses: {which_one_class: 'Which {B}?'}\n")
    assert "unknown placeholder {B}; this response may use {A}" in refused(path)
    path = write(tmp_path, GOOD.replace("domain: shop\n", ""))
    assert refused(path) == f"{path}:1: domain: missing: expected the domain's name: lower-case letters, digits, _ or - (like workbench)"
    assert "no such domain file" in refused(tmp_path / "nowhere.yaml")


def test_a_lexicon_resolves_only_its_own_labels():
    lexicon = Lexicon(["drill"], {"drill": ("power drill",)}, ["garage"])
    assert lexicon.resolve_hint("that cordless power drill") == "drill"
    assert lexicon.resolve_hint("cup") is None and lexicon.is_room("the garage")
    assert lexicon.is_generic_reference("that thing") and not lexicon.is_generic_reference("drill")


def test_a_tiny_domain_generates_requests_of_its_own_skills_and_labels():
    from dialog_agent.nlu_io import ApiCall, parse_source, parse_target
    from nlu_data.generate import generate_split

    tiny = load_domain(TINY)
    samples = generate_split(None, "train", 300, seed=0, domain=tiny)
    assert len(samples) == 300
    calls = [parse_target(s.target, tiny.verbs, tiny.response_templates()) for s in samples]
    verbs = {call.verb for call in calls if isinstance(call, ApiCall)}
    assert verbs == {"carry", "charge", "recycle"}
    assert all(set(parse_source(s.source).labels) <= set(tiny.labels) for s in samples)
    assert any(s.target.startswith("Which of the ") for s in samples)  # the domain's wording
    assert any(s.target == "charge #lamp" for s in samples) or any("charge #" in s.target for s in samples)
    said = " ".join(s.source for s in samples)
    assert "plug in" in said and "throw away" in said  # multi-word skill words
    assert any(s.target.startswith("carry ") and s.target.endswith(", mailroom") for s in samples)


def test_an_activity_without_a_skill_word_is_named():
    from nlu_data.activities import ActivityError
    from nlu_data.generate import generate_split

    shop = Path(__file__).resolve().parent / "data" / "tiny_domain" / "domain.yaml"
    text = shop.read_text(encoding="utf-8").replace("activities: activities.txt", "activities: [sweep the floor, charge the phone]")
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "domain.yaml"
        path.write_text(text, encoding="utf-8")
        with pytest.raises(ActivityError, match="'sweep the floor' starts with no word of a skill"):
            generate_split(None, "train", 10, seed=0, domain=load_domain(path))


def test_a_skill_said_as_a_question_gets_no_request_frame(tmp_path):
    from nlu_data.generate import generate_split

    path = write(tmp_path, """\
domain: finder
skills:
  carry: {say: [bring], second: [place]}
  find: {say: [find, "where is {x}"]}
objects: {hammer: {}, saw: {}, box: {container: true}}
places: [shelf]
activities: [find the hammer, where is the saw, bring the saw to the shelf, find the box, bring the hammer]
""")
    samples = generate_split(None, "train", 200, seed=0, domain=load_domain(path))
    asked = [s for s in samples if s.surface_verb == "where is {x}"]
    assert asked and all(s.frame == "plain" for s in asked)
    assert not any(" you where" in s.source.lower() or "please where" in s.source.lower() for s in asked)


def test_a_model_directory_carries_its_domain(tmp_path):
    from dialog_agent.domains.model_dir import card_entry, check_fits, copy_domain, model_domain

    tiny = load_domain(TINY)
    entry = copy_domain(tiny, tmp_path)
    assert entry["file"] == "domain/domain.yaml" and entry["verbs"] == ["carry", "charge", "recycle"]
    assert (tmp_path / "domain" / "activities.txt").is_file()
    assert (tmp_path / "domain" / "scenes" / "two_lamps.json").is_file()
    back = model_domain(tmp_path, {"domain": entry})
    assert back.verbs == tiny.verbs and back.sha256 == tiny.sha256 and back.path.parent == tmp_path / "domain"
    kitchen = kitchen_domain()
    assert model_domain(tmp_path, {}) is kitchen  # a card from before domains: the kitchen
    shipped = card_entry(kitchen)
    assert shipped["shipped"] is True and "file" not in shipped
    assert model_domain(tmp_path, {"domain": shipped}) is kitchen
    with pytest.raises(DomainError, match="the domain kitchen does not fit the model"):
        check_fits(kitchen, {"domain": entry}, tmp_path)
    (tmp_path / "domain" / "activities.txt").write_text("charge the lamp\n", encoding="utf-8")
    with pytest.raises(DomainError, match="not the ones the model was trained with"):
        model_domain(tmp_path, {"domain": entry})
