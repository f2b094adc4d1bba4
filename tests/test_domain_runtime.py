"""`--domain` reaches the run time: a scene of a tiny domain's labels is read (and a kitchen
label refused), a story that says `domain:` checks its calls with that domain's skills, and
the dialog answers with the domain's labels and wording."""
from __future__ import annotations

from pathlib import Path

import pytest

from cli.main import main
from dialog_agent.domains import load_domain
from dialog_agent.nlu.base import MeaningNLU
from dialog_agent.perception.scene_file import SceneFileError, load_scene
from dialog_agent.stories.loader import StoryError, load_story
from dialog_agent.stories.runner import run_story

TINY_DIR = Path(__file__).resolve().parent / "data" / "tiny_domain"
TINY = load_domain(TINY_DIR)
SCENE = TINY_DIR / "scenes" / "two_lamps.json"
STORY = f"""\
name: charge one of two lamps
domain: {TINY_DIR / 'domain.yaml'}
scene: two_lamps
turns:
  - user: "charge this"
    expect: "Which of the lamps do you mean?"
  - user: "the green one"
    expect_call: "charge #lamp"
    expect_grounded: 2
  - point: [3]
  - user: "recycle this"
    expect_call: "recycle #crate"
"""


class TinyNLU(MeaningNLU):
    """Knows the meanings of a few requests of the tiny domain, and serves that domain."""

    domain = TINY
    meanings = {"charge this": "charge #", "recycle this": "recycle #"}

    def meaning(self, source):
        return self.meanings.get(source.utterance)


def test_the_scene_reader_takes_the_labels_of_the_domain():
    scene = load_scene(SCENE, TINY)
    assert [o.label for o in scene.objects] == ["lamp", "lamp", "crate"]
    with pytest.raises(SceneFileError, match=r"objects\[0\]\.label: expected a COCO label"):
        load_scene(SCENE)  # the kitchen knows no lamp
    kitchen_scene = Path(__file__).resolve().parents[1] / "dialog_agent" / "scenes" / "two_cups.json"
    with pytest.raises(SceneFileError, match=r"expected a label of the tiny domain \(e.g. stapler, lamp, phone\), got 'cup'"):
        load_scene(kitchen_scene, TINY)


def test_a_story_of_the_domain_runs_with_its_skills_labels_and_wording(tmp_path):
    path = tmp_path / "tiny_story.yaml"
    path.write_text(STORY, encoding="utf-8")
    story = load_story(path)
    assert story.domain is TINY and story.scene.path == SCENE
    result = run_story(story, TinyNLU())
    assert result.passed, [o.failures for o in result.outcomes]
    assert result.outcomes[0].reply.text == "Which of the lamps do you mean?"  # the domain's wording


def test_a_call_of_another_domain_is_refused_when_the_story_is_read(tmp_path):
    path = tmp_path / "kitchen_story.yaml"
    path.write_text(STORY.replace(f"domain: {TINY_DIR / 'domain.yaml'}\n", "").replace(
        "scene: two_lamps", f"scene: {SCENE}"), encoding="utf-8")
    with pytest.raises(StoryError, match="unknown verb 'charge'"):
        load_story(path)
    path.write_text(STORY.replace(str(TINY_DIR / "domain.yaml"), "nowhere.yaml"), encoding="utf-8")
    with pytest.raises(StoryError, match=r"kitchen_story.yaml:2: domain: .*no such domain file"):
        load_story(path)


def test_a_story_run_on_the_nlu_of_another_domain_is_an_error(tmp_path):
    class KitchenNLU(TinyNLU):
        domain = load_domain("kitchen")

    path = tmp_path / "tiny_story.yaml"
    path.write_text(STORY, encoding="utf-8")
    result = run_story(load_story(path), KitchenNLU())
    assert result.status == "error" and "the story is for the domain tiny, the NLU serves kitchen" in result.error


def test_data_generate_and_predict_take_the_domain_option(tmp_path, capsys):
    assert main(["data", "generate", "--domain", str(TINY_DIR), "--out", str(tmp_path / "d"),
                 "--size", "60", "--no-hf"]) == 0
    assert '"name": "tiny"' in (tmp_path / "d" / "meta.json").read_text(encoding="utf-8")
    assert main(["data", "generate", "--domain", str(tmp_path / "none.yaml"), "--out", str(tmp_path / "e")]) == 2
    assert "--domain " in capsys.readouterr().err


def test_a_stored_turn_of_another_domain_reads_back():
    from dialog_agent.dialog.state import DialogState, Turn, TurnKind
    from dialog_agent.nlu_io import ApiCall, TargetGrammarError, parse_meaning

    turn = Turn(TurnKind.API_CALL, "charge #lamp", DialogState.RESOLVED, api_call=ApiCall("charge", ("#lamp",)))
    assert Turn.from_dict(turn.to_dict()).api_call == turn.api_call  # a store holds any domain's calls
    with pytest.raises(TargetGrammarError, match="unknown verb 'charge'"):
        parse_meaning("charge #lamp")  # the kitchen's grammar has no such skill


def test_predict_refuses_a_domain_that_does_not_fit_the_model(capsys):
    assert main(["predict", "--model", "minilm", "--domain", str(TINY_DIR)]) == 2  # the kitchen's model
    err = capsys.readouterr().err
    assert "the domain tiny does not fit the model" in err and err.count("\n") == 1
    assert main(["predict", "--domain", str(TINY_DIR)]) == 2
    assert "the domain tiny ships no trained model: give --model DIR" in capsys.readouterr().err
    assert main(["predict", "--domain", "nowhere.yaml"]) == 2
    assert "--domain nowhere.yaml: no such domain file" in capsys.readouterr().err


def test_a_story_without_a_domain_key_is_read_on_the_domain_of_the_model_it_runs_on(tmp_path, capsys):
    path = tmp_path / "no_domain_key.yaml"
    path.write_text(STORY.replace(f"domain: {TINY_DIR / 'domain.yaml'}\n", "").replace(
        "scene: two_lamps", f"scene: {SCENE}"), encoding="utf-8")
    story = load_story(path, TINY)  # what `test --model DIR` does with the model's domain
    assert story.domain is TINY
    assert run_story(story, TinyNLU()).passed
    workbench_story = Path(__file__).resolve().parents[1] / "stories" / "workbench" / "02_charge_this_drill.yaml"
    text = workbench_story.read_text(encoding="utf-8")
    bare = tmp_path / "bare_workbench.yaml"
    bare.write_text("\n".join(line for line in text.splitlines() if not line.startswith("domain:")) + "\n",
                    encoding="utf-8")
    assert main(["test", "--model", "workbench", "--threads", "1", str(bare)]) == 0
    assert "1 passed" in capsys.readouterr().out
