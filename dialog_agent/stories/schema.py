"""The declared schema of a story file (pydantic v2): field types, bounds and messages.

Each field's `description` is what the error message says it expects, so a rule and its
message are written once. The loader (`stories.loader`) reads the YAML, validates it here,
checks what needs the scene (object ids), and builds the plain `stories.model` objects.
The bounds are generous for hand-written stories and keep a hostile file cheap to refuse.
"""
from __future__ import annotations

from typing import Annotated, Any, ClassVar, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, ValidationInfo, model_validator
from pydantic_core import PydanticCustomError

from dialog_agent.nlu_io import ApiCall, TargetGrammarError, parse_target
from dialog_agent.schema_errors import SCHEMA_MESSAGE
from dialog_agent.stories.model import CLARIFIERS, DIALOG_STATES, NO_OBJECT, TURN_KINDS

MAX_ID = 2**31 - 1
MAX_IDS = 1000
MAX_TURNS = 10_000
MAX_TEXT = 10_000  # characters in one utterance or expected reply
MAX_AFTER_S = 86_400.0
MAX_WINDOW_S = 3_600.0
MAX_ROUNDS = 100

_STRICT = ConfigDict(strict=True, extra="forbid", frozen=True)
IDS_EXPECTED = "a list of object ids like [2, 5]"


def _is_id(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and 0 <= value <= MAX_ID


def _is_none_word(value: Any) -> bool:
    return value is None or (isinstance(value, str) and value.strip().lower() == NO_OBJECT)


def _ids(value: Any) -> tuple[int, ...]:
    if isinstance(value, list) and len(value) <= MAX_IDS and all(_is_id(v) for v in value):
        return tuple(value)
    raise ValueError(IDS_EXPECTED)


def _point(value: Any) -> tuple[int, ...] | None:
    """`none`/null/false: no gesture (None); an id or a list of ids: the ids pointed at."""
    if _is_none_word(value) or value is False:
        return None
    return _ids([value] if _is_id(value) else value)


def _grounded(value: Any) -> int | str:
    if _is_none_word(value):
        return NO_OBJECT
    if _is_id(value):
        return value
    raise ValueError("not an object id")


def _lower_word(value: Any) -> Any:
    return value.strip().lower() if isinstance(value, str) else value


def _kind(value: Any) -> Any:
    return "none" if value is None else _lower_word(value)  # `expect_kind: ~` means no reply


def _api_call(value: Any, info: ValidationInfo) -> str | None:
    """An API call of the story's domain (validation context `domain`; None: the kitchen)."""
    if value is None:  # `expect_call: ~` checks nothing, like leaving it out
        return None
    if not isinstance(value, str) or len(value) > MAX_TEXT:
        raise ValueError("not a string")
    domain = (info.context or {}).get("domain")
    try:
        parsed = parse_target(value, domain.verbs, domain.response_templates()) if domain else parse_target(value)
    except TargetGrammarError as error:
        raise PydanticCustomError(
            SCHEMA_MESSAGE, "expected an API call like 'carry #cup' ({error})", {"error": str(error)}
        ) from None
    if not isinstance(parsed, ApiCall):
        raise PydanticCustomError(
            SCHEMA_MESSAGE, "expected an API call, got one of the responses (use expect: for replies)"
        )
    return parsed.format()


def _api_calls(value: Any, info: ValidationInfo) -> tuple[str, ...] | None:
    """`expect_calls`: a non-empty list of API calls, in the order they must go out."""
    if value is None:
        return None
    if not isinstance(value, list) or not value:
        raise ValueError("not a non-empty list")
    return tuple(_api_call(item, info) or "" for item in value)


def _scene_shorthand(value: Any) -> Any:
    """`scene: kitchen_table` is `scene: {name: kitchen_table}` (a name or a path)."""
    return {"name": value} if isinstance(value, str) and value.strip() else value


Seconds = Annotated[float, Field(allow_inf_nan=False)]
Text = Annotated[str, Field(max_length=MAX_TEXT)]


class SceneDoc(BaseModel):
    """`scene:` as a mapping: a demo scene `name` or a JSON `file`, and an initial gesture."""

    model_config = _STRICT
    name: str = Field(None, max_length=1000, description="a demo scene name or a scene JSON path")
    file: str = Field(None, max_length=1000, description="a scene JSON path")
    pointed: Annotated[tuple[int, ...], BeforeValidator(_ids)] = Field(
        None, description=IDS_EXPECTED)
    pointing: bool = Field(None, description="true or false")

    @model_validator(mode="after")
    def _one_source(self) -> "SceneDoc":
        if ("name" in self.model_fields_set) == ("file" in self.model_fields_set):
            raise PydanticCustomError(
                SCHEMA_MESSAGE, "expected exactly one of name (demo scene) or file (JSON path)")
        return self


class ConfigDoc(BaseModel):
    """`config:`: the dialog manager settings; an absent key keeps the StoryConfig default."""

    model_config = _STRICT
    max_rounds: int = Field(None, ge=1, le=MAX_ROUNDS,
                            description=f"a whole number >= 1 (at most {MAX_ROUNDS})")
    confirm: bool = Field(None, description="true or false")
    clarifier: Literal[CLARIFIERS] = Field(None, description=f"one of {', '.join(CLARIFIERS)}")
    pointing_window_s: Seconds = Field(
        None, gt=0, le=MAX_WINDOW_S, description=f"a number of seconds > 0 (at most {MAX_WINDOW_S:g})")


class TurnDoc(BaseModel):
    """One turn: `user:` or `point:`, an optional delay, and the expectations."""

    EXPECTED: ClassVar[str] = "a mapping with user: or point: and expectations"
    model_config = _STRICT
    user: Text = Field(None, description="the utterance as a string")
    point: Annotated[Any, BeforeValidator(_point)] = Field(
        None, description="a list of object ids like [2, 5], [] (a gesture that hits nothing) "
                          "or none (no gesture)")
    after: Seconds = Field(0.0, ge=0, le=MAX_AFTER_S,
                           description=f"a number of seconds >= 0 (at most {MAX_AFTER_S:g})")
    expect: Text | None = Field(None, description="the exact reply as a string")
    expect_call: Annotated[str | None, BeforeValidator(_api_call)] = Field(
        None, description="an API call like 'carry #cup'")
    expect_calls: Annotated[Any, BeforeValidator(_api_calls)] = Field(
        None, description="a non-empty list of API calls like ['carry #fork', 'carry #knife']")
    expect_note: Text | None = Field(None, description="the exact sentence said before the reply")
    expect_grounded: Annotated[Any, BeforeValidator(_grounded)] = Field(
        None, description="an object id or none")
    expect_state: Annotated[Literal[DIALOG_STATES] | None, BeforeValidator(_lower_word)] = Field(
        None, description=f"one of {', '.join(DIALOG_STATES)}")
    expect_kind: Annotated[Literal[TURN_KINDS], BeforeValidator(_kind)] = Field(
        None, description=f"one of {', '.join(TURN_KINDS)}")

    @model_validator(mode="after")
    def _user_or_point(self) -> "TurnDoc":
        if ("user" in self.model_fields_set) == ("point" in self.model_fields_set):
            raise PydanticCustomError(
                SCHEMA_MESSAGE,
                "expected exactly one of user: (an utterance) or point: (a perception event)")
        return self


def _config_or_default(value: Any) -> Any:
    return {} if value is None else value


class StoryDoc(BaseModel):
    """A whole story file."""

    model_config = _STRICT
    name: str = Field(None, min_length=1, max_length=1000, pattern=r"\S",
                      description="a non-empty string")
    description: Text = Field("", description="a string")
    domain: str = Field(None, min_length=1, max_length=1000, pattern=r"\S",
                        description="a shipped domain (kitchen, workbench) or a domain file path "
                                    "relative to the story")
    scene: Annotated[SceneDoc, BeforeValidator(_scene_shorthand)] = Field(
        description="a demo scene name, a scene JSON path, or a mapping with name|file and "
                    "optional pointed/pointing")
    config: Annotated[ConfigDoc, BeforeValidator(_config_or_default)] = Field(
        default_factory=ConfigDoc, description="a mapping with max_rounds, confirm, clarifier, "
                                               "pointing_window_s")
    turns: list[TurnDoc] = Field(min_length=1, max_length=MAX_TURNS,
                                 description=f"a non-empty list of turns (at most {MAX_TURNS})")


STORY_EXPECTED = "a mapping with the keys scene and turns"
