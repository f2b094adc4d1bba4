"""The strings the NLU reads and writes (DESIGN §2-3): parse, validate, format.

Source: `p | o1, ..., oN | utterance`.  Target: an API call `VERB ARG1[, ARG2]` or one of the
seven responses of `prompts/responses.yaml`.  Every model output passes `parse_target`
before anyone acts on it: a string that breaks the grammar raises `TargetGrammarError`.

The model itself is trained on the *meaning* of a target (`meaning` grammar below): the
same as an API call, except that the slot grounded by pointing is written `#` (a generic
reference: "this", "that fruit") or `#hint` (the noun the user said: "this apple" ->
`#apple`).  `dialog_agent.decision.decide` turns a meaning plus the candidates into the
exact target string, so the sentences come from `prompts/`, not from the network.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import prompts

VERB_CLASSES_FILE = Path(__file__).resolve().parent / "data" / "verb_classes.txt"


class SourceFormatError(ValueError):
    """A source string that is not `p | objects | utterance`."""


class TargetGrammarError(ValueError):
    """A target (or meaning) string that is neither an API call nor a known response."""


@dataclass(frozen=True)
class Source:
    """A parsed NLU input. `labels` keeps cache order and repeats (it is a multiset)."""

    pointing: bool
    labels: tuple[str, ...]
    utterance: str

    def format(self) -> str:
        """Canonical string form: `yes | apple, bowl | bring me that`."""
        return f"{'yes' if self.pointing else 'no'} | {', '.join(self.labels)} | {self.utterance}"


def parse_source(text: str) -> Source:
    """Parse `p | o1, ..., oN | u`, accepting what real producers emit (DESIGN §2):
    trailing commas, empty lists, extra spaces, mixed case; a `|` inside u stays in u."""
    if text is None or not text.strip():
        raise SourceFormatError("empty input line: expected 'p | objects | utterance'")
    parts = text.split("|", 2)
    if len(parts) < 3:
        raise SourceFormatError(
            f"expected 'p | objects | utterance' with two '|' separators, got {text.strip()!r}"
        )
    flag = parts[0].strip().lower()
    if flag not in ("yes", "no"):
        raise SourceFormatError(f"pointing flag must be 'yes' or 'no', got {parts[0].strip()!r}")
    labels = tuple(
        " ".join(label.split()).lower() for label in parts[1].split(",") if label.strip()
    )
    utterance = " ".join(parts[2].split())
    if not utterance:
        raise SourceFormatError("the utterance after the second '|' is empty")
    return Source(pointing=flag == "yes", labels=labels, utterance=utterance)


@lru_cache(maxsize=1)
def verb_classes() -> frozenset[str]:
    """The EPIC-KITCHENS-100 verb class keys allowed as API call verbs."""
    words = VERB_CLASSES_FILE.read_text(encoding="utf-8").split()
    return frozenset(words)


@dataclass(frozen=True)
class ApiCall:
    """`verb arg1[, arg2]`; an argument starting with `#` is grounded by pointing."""

    verb: str
    args: tuple[str, ...]

    def format(self) -> str:
        return f"{self.verb} {', '.join(self.args)}"

    @property
    def grounded_index(self) -> int | None:
        """Position of the `#` argument, if any."""
        for index, arg in enumerate(self.args):
            if arg.startswith("#"):
                return index
        return None


@dataclass(frozen=True)
class Response:
    """One of the seven responses; `slots` are its placeholder groups (X, A, or the list)."""

    key: str
    text: str
    slots: tuple[str, ...] = field(default_factory=tuple)


_ARG_RE = re.compile(r"^#?[a-z0-9][a-z0-9 '\-./&:]*$|^#$")


def _parse_call(text: str, *, allow_bare_hash: bool) -> ApiCall:
    stripped = text.strip()
    verb, _, rest = stripped.partition(" ")
    if verb not in verb_classes():
        raise TargetGrammarError(f"unknown verb {verb!r} in {stripped!r}")
    args = tuple(arg.strip() for arg in rest.split(","))
    if not rest.strip() or len(args) > 2 or any(not arg for arg in args):
        raise TargetGrammarError(f"an API call needs one or two arguments: {stripped!r}")
    for arg in args:
        if not _ARG_RE.match(arg) or (arg == "#" and not allow_bare_hash) or "  " in arg:
            raise TargetGrammarError(f"malformed argument {arg!r} in {stripped!r}")
    if sum(arg.startswith("#") for arg in args) > 1:
        raise TargetGrammarError(f"at most one '#' argument is allowed: {stripped!r}")
    return ApiCall(verb=verb, args=args)


@lru_cache(maxsize=1)
def _response_patterns() -> tuple[tuple[str, re.Pattern[str], tuple[str, ...]], ...]:
    """A regex per response template; placeholder groups become named captures."""
    patterns = []
    for key, template in prompts.load("responses").items():
        names: list[str] = []
        regex = ""
        for literal, name, _, _ in _formatter_parse(template):
            regex += re.escape(literal)
            if name is not None:
                if name in names:
                    regex += f"(?P={name})"
                else:
                    names.append(name)
                    regex += f"(?P<{name}>.+?)"
        patterns.append((key, re.compile(f"^{regex}$"), tuple(names)))
    return tuple(patterns)


def _formatter_parse(template: str):
    import string

    return string.Formatter().parse(template)


def parse_response(text: str) -> Response | None:
    """Match one of the seven responses; None when `text` is none of them."""
    stripped = text.strip()
    for key, pattern, names in _response_patterns():
        match = pattern.match(stripped)
        if match:
            slots = tuple(match.group(name) for name in names if name != "X_plural")
            return Response(key=key, text=stripped, slots=slots)
    return None


def parse_target(text: str) -> ApiCall | Response:
    """Validate a final NLU output (DESIGN §3). Raises TargetGrammarError when malformed."""
    if text is None or not text.strip():
        raise TargetGrammarError("empty NLU output")
    response = parse_response(text)
    if response is not None:
        return response
    return _parse_call(text, allow_bare_hash=False)


def parse_meaning(text: str) -> ApiCall:
    """Validate a model output in the meaning grammar (an API call where `#` may stand alone
    or carry the user's hint noun). Raises TargetGrammarError when malformed."""
    if text is None or not text.strip():
        raise TargetGrammarError("empty NLU output")
    return _parse_call(text, allow_bare_hash=True)
