"""`dialog-agent interactive` (as `rasa interactive`): a chat in which the user may correct
the robot's last reply with `/correct REPLY` (an API call such as `carry #cup`, or the
sentence it should have said).

Each correction writes two things into the corrections folder: the conversation up to that
reply as a story whose last turn expects the corrected reply (`corrected-ID-N.yaml`, for
`dialog-agent test`), and, when a meaning of the NLU's reading gives that reply, the
corrected request as a training example (`corrections.jsonl`, the generator's JSONL format,
for the next `train`). The robot cannot act on a reply it did not give, so the chat then
goes on in a new conversation (same scene and gesture).
"""
from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import Any

import prompts
from dialog_agent.chat.commands import CORRECT, Command
from dialog_agent.chat.session import ChatSession
from dialog_agent.corrections import corrected_expectations, training_example
from dialog_agent.dialog.state import ConversationState, EventKind
from dialog_agent.stories.export import ExportError, story_of, write_story

EXAMPLES_FILE = "corrections.jsonl"


def last_exchange(conv: ConversationState) -> tuple[int, int] | None:
    """(index of the user turn or gesture, index of the reply to it) of the last reply in
    the conversation's log; None when there is no reply to correct."""
    events = conv.events
    end = next((i for i in range(len(events) - 1, -1, -1)
                if events[i].kind == EventKind.SYSTEM_SAID), None)
    if end is None:
        return None
    for i in range(end - 1, -1, -1):
        if events[i].kind == EventKind.SYSTEM_SAID:
            return None  # a reply to no utterance (an empty line): nothing a story can hold
        if events[i].kind in (EventKind.USER_SAID, EventKind.PERCEPTION):
            return i, end
    return None


class InteractiveSession(ChatSession):
    """A chat session that also takes `/correct REPLY` and saves what it is told."""

    extra_commands = (CORRECT,)

    def __init__(self, *args: Any, corrections_dir: str | Path, **options: Any) -> None:
        self.corrections_dir = Path(corrections_dir)
        super().__init__(*args, **options)

    def _cmd_correct(self, command: Command) -> bool:
        conv = self.manager.state(self.cid)
        exchange = last_exchange(conv)
        if exchange is None:
            self.tell("nothing_to_correct", "bold red")
            return True
        start, end = exchange
        reply = " ".join(command.argument.split())
        try:
            path = self._write_story(replace(conv, events=conv.events[: end + 1]), reply)
        except (ExportError, OSError) as error:
            self.tell("correction_failed", "bold red", reason=error)
            return True
        self.tell("correction_story", "green", path=path)
        self._write_example(conv, conv.events[start:end], reply)
        self.cid = self.manager.start()
        self._record_scene(self.scene.path)
        self.tell("correction_new_conversation", "dim", cid=self.cid)
        return True

    def _write_story(self, held: ConversationState, reply: str) -> Path:
        """The conversation up to the corrected reply, its last turn expecting `reply`."""
        story = story_of(held)
        last = story["turns"][-1]
        for key in [k for k in last if k.startswith("expect")]:
            del last[key]
        last.update(corrected_expectations(reply, held.gesture.entries, getattr(self.nlu, "domain", None)))
        story["name"] = prompts.sentence("stories", "corrected_name", cid=held.id)
        story["description"] = prompts.sentence("stories", "corrected_description",
                                                cid=held.id, reply=reply)
        number = 1
        while (self.corrections_dir / f"corrected-{_safe(held.id)}-{number}.yaml").exists():
            number += 1
        return write_story(story, self.corrections_dir / f"corrected-{_safe(held.id)}-{number}.yaml")

    def _write_example(self, conv: ConversationState, turn_events: list, reply: str) -> None:
        """The corrected request as a training example, from the NLU run of that turn."""
        runs = [e for e in turn_events if e.kind == EventKind.NLU_RAN]
        if not runs:
            self.tell("correction_no_nlu", "yellow")
            return
        data = runs[-1].data
        beam = [str(h.get("text", "")) for h in data.get("hypotheses") or []]
        beam.insert(0, str(data.get("meaning") or ""))
        example = training_example(str(data.get("source", "")), reply,
                                   [m for m in beam if m], conversation=conv.id,
                                   domain=getattr(self.nlu, "domain", None))
        if example is None:
            self.tell("correction_no_example", "yellow", source=data.get("source", ""))
            return
        path = self.corrections_dir / EXAMPLES_FILE
        try:
            with path.open("a", encoding="utf-8") as handle:
                handle.write(json.dumps(example, ensure_ascii=False) + "\n")
        except OSError as error:
            self.tell("correction_failed", "bold red", reason=error)
            return
        self.tell("correction_example", "green", path=path, source=example["source"],
                  meaning=example["meaning"])


def _safe(conversation_id: str) -> str:
    from dialog_agent.stories.export import story_file_name

    return story_file_name(conversation_id)[len("conversation-"):-len(".yaml")]
