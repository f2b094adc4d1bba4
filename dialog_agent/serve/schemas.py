"""The JSON bodies of the service (docs/serve.md), as pydantic models: they are the contract.

Every request model forbids unknown fields and bounds what it accepts (text length, number
of objects, box = 4 finite numbers, labels the NLU source grammar can carry), so a bad
request is a 422 naming the field before it reaches the dialog manager. Response models are
what FastAPI writes into the OpenAPI schema.
"""
from __future__ import annotations

from typing import Annotated, Any

from pydantic import AfterValidator, BaseModel, ConfigDict, Field
from pydantic_core import PydanticCustomError

from dialog_agent.nlu_io import SourceFormatError, check_label
from dialog_agent.serve.settings import (
    CONVERSATION_ID_PATTERN,
    MAX_ATTRIBUTES,
    MAX_ID,
    MAX_OBJECTS,
    MAX_TEXT_CHARS,
)

_REQUEST = ConfigDict(extra="forbid")


def _label(value: str) -> str:
    try:
        return check_label(value)
    except SourceFormatError as error:
        raise PydanticCustomError("label", "{reason}", {"reason": str(error)}) from None


def _unique_ids(objects: list["ObjectIn"] | None) -> list["ObjectIn"] | None:
    seen: set[int] = set()
    for obj in objects or ():
        if obj.id in seen:
            raise PydanticCustomError("unique_id", "object id {id} is listed twice", {"id": obj.id})
        seen.add(obj.id)
    return objects


ConversationId = Annotated[str, Field(pattern=CONVERSATION_ID_PATTERN)]
ObjectId = Annotated[int, Field(ge=0, le=MAX_ID)]
Finite = Annotated[float, Field(allow_inf_nan=False)]
Label = Annotated[str, Field(max_length=200), AfterValidator(_label)]
Scalar = Annotated[str, Field(max_length=100)] | bool | int | Finite
Text = Annotated[str, Field(max_length=MAX_TEXT_CHARS)]


class NewConversation(BaseModel):
    """POST /conversations: an optional demo scene (for trying it without a robot) and id."""

    model_config = _REQUEST
    scene: Annotated[str, Field(max_length=100)] | None = None
    id: ConversationId | None = None


class ObjectIn(BaseModel):
    """One object the robot sees (its own id), as the pointing cache keeps it."""

    model_config = _REQUEST
    id: ObjectId
    label: Label
    box: Annotated[list[Finite], Field(min_length=4, max_length=4)]
    score: Annotated[float, Field(ge=0.0, le=1.0)] = 1.0
    attributes: Annotated[dict[Annotated[str, Field(max_length=40)], Scalar],
                          Field(max_length=MAX_ATTRIBUTES)] = Field(default_factory=dict)


class PerceptionIn(BaseModel):
    """POST /conversations/{id}/perception: what the robot points at now (`objects`), or,
    in a demo-scene conversation, the scene objects pointed at (`pointed`). `pointing`
    defaults to "some object is given"."""

    model_config = _REQUEST
    pointing: bool | None = None
    objects: Annotated[list[ObjectIn], Field(max_length=MAX_OBJECTS),
                       AfterValidator(_unique_ids)] | None = None
    pointed: Annotated[list[ObjectId], Field(max_length=MAX_OBJECTS)] | None = None


class MessageIn(BaseModel):
    """POST /conversations/{id}/messages: one user utterance."""

    model_config = _REQUEST
    text: Text


class RasaMessageIn(BaseModel):
    """POST /webhooks/rest/webhook, Rasa's REST channel body (`metadata` accepted, unused)."""

    model_config = _REQUEST
    sender: ConversationId
    message: Text
    metadata: dict[str, Any] | None = None


class ObjectOut(BaseModel):
    id: int
    label: str
    box: list[float]
    score: float


class CallOut(BaseModel):
    """An API call: its text, verb and arguments, the object its `#` argument grounds and the
    scene object its other argument names (when exactly one is visible)."""

    text: str
    verb: str
    args: list[str]
    grounded: ObjectOut | None = None
    other: ObjectOut | None = None


class ReplyOut(BaseModel):
    """What the robot answers to an utterance or a gesture. `candidate` is the object a
    confirmation question asks about ("Do you mean the red apple?"), else null. `calls` is
    every API call of the reply in the order the executive runs them ("give me the fork and
    the knife": two), the last one being `call`; `note` a sentence said before `text`
    ("OK, I drop my question."), else null."""

    kind: str
    text: str
    state: str
    call: CallOut | None = None
    candidate: ObjectOut | None = None
    calls: list[CallOut] = []
    note: str | None = None


class HeardOut(ReplyOut):
    """The reply to a recording: what the robot heard (`heard`), how sure it is of it
    (`confidence`: the lowest posterior probability of a heard word, 1.0 for none) and its
    answer to that, as to a typed message. Nothing heard: `kind` "not_caught", the "Sorry, I
    did not catch that." prompt as `text`, `heard` "", and the conversation unchanged.
    Words heard but less sure than the server's `--min-confidence`: `kind` "not_sure", the
    "please say it again" prompt as `text`, `heard` the words, the conversation unchanged."""

    heard: str
    confidence: float = 1.0


class PerceptionOut(BaseModel):
    """The conversation's state after a perception update; `reply` when the gesture answered
    an open question, else `note` may say why it did not."""

    state: str
    reply: ReplyOut | None = None
    note: str | None = None


class CreatedOut(BaseModel):
    id: str
    scene: str | None = None
    state: str


class ConversationOut(BaseModel):
    """GET /conversations/{id}: state, query, pointing cache, turns, and the transcript that
    `dialog-agent conversations show` prints."""

    id: str
    state: str
    original_query: str | None
    scene: str | None
    cache: dict[str, Any]
    turns: list[dict[str, Any]]
    transcript: list[str]


class ConversationSummary(BaseModel):
    id: str
    state: str
    original_query: str | None
    updated_at: float
    turns: int


class ConversationList(BaseModel):
    conversations: list[ConversationSummary]


class RasaReply(BaseModel):
    recipient_id: str
    text: str
    custom: dict[str, Any]


class ErrorOut(BaseModel):
    """Every error answer: one line; `error_id` for a 500, to find it in the server log."""

    error: str
    error_id: str | None = None


class HealthOut(BaseModel):
    status: str
    conversations_open: int


class VersionOut(BaseModel):
    version: str
    model: str
    store: str
