"""The strings the NLU reads and writes (DESIGN §2-3): parse, validate, format.

Source: `p | o1, ..., oN | utterance`.  Target: an API call `VERB ARG1[, ARG2]` or one of the
seven responses of `prompts/responses.yaml`.  Every model output passes `parse_target`
before anyone acts on it: a string that breaks the grammar raises `TargetGrammarError`.

The model itself is trained on the *meaning* of a target (`meaning` grammar below): the
same as an API call, except that the slot grounded by pointing is written `#` (a generic
reference: "this", "that fruit") or `#hint` (the noun the user said: "this apple" ->
`#apple`).  `dialog_agent.decision.decide` turns a meaning plus the candidates into the
exact target string, so the sentences come from `prompts/`, not from the network.

Labels become API call arguments (`carry #cup`), so `parse_source` only accepts a label that
can be one: after lower-casing and collapsing white space it must be 1-60 characters of
`a-z 0-9`, space and `' - . / & :`, starting with a letter or digit (the argument grammar
without `#`). Anything else (`#cup`, `{x}`, a control or format character, an overlong
label) is refused with a `SourceFormatError`; `,` and `|` cannot occur in a label because
they separate the fields. In the utterance, format characters (zero-width spaces, bidi
marks) are dropped and control characters count as white space. A leading UTF-8 BOM is
ignored. Error messages quote at most `QUOTE_CHARS` characters of the bad input.
"""
from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Container, Mapping

import prompts
from dialog_agent.label_text import (  # noqa: F401  (the source format's label rule, re-exported)
    MAX_LABEL_CHARS, QUOTE_CHARS, SourceFormatError, check_label, excerpt,
)

MAX_SOURCE_CHARS = 4096  # a source line longer than this is refused (the model reads 128 tokens)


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


def _clean_utterance(text: str) -> str:
    """Drop format characters, read control characters as spaces, collapse white space."""
    if text.isascii() and text.isprintable():
        return " ".join(text.split())
    chars = []
    for char in text:
        category = unicodedata.category(char)
        if category == "Cf":
            continue
        chars.append(" " if category == "Cc" else char)
    return " ".join("".join(chars).split())


def parse_source(text: str) -> Source:
    """Parse `p | o1, ..., oN | u`, accepting what real producers emit (DESIGN §2):
    trailing commas, empty lists, extra spaces, mixed case, a leading BOM; a `|` inside u
    stays in u. Labels an API call cannot carry are refused (module docstring)."""
    if text is None or not text.strip():
        raise SourceFormatError("empty input line: expected 'p | objects | utterance'")
    text = text.lstrip("\ufeff")
    if len(text) > MAX_SOURCE_CHARS:
        raise SourceFormatError(
            f"input line is longer than the {MAX_SOURCE_CHARS} characters accepted"
        )
    parts = text.split("|", 2)
    if len(parts) < 3:
        raise SourceFormatError(
            f"expected 'p | objects | utterance' with two '|' separators, got {excerpt(text.strip())}"
        )
    flag = parts[0].strip().lower()
    if flag not in ("yes", "no"):
        raise SourceFormatError(f"pointing flag must be 'yes' or 'no', got {excerpt(parts[0].strip())}")
    labels = tuple(check_label(label) for label in parts[1].split(",") if label.strip())
    utterance = _clean_utterance(parts[2])
    if not utterance:
        raise SourceFormatError("the utterance after the second '|' is empty")
    return Source(pointing=flag == "yes", labels=labels, utterance=utterance)


def verb_classes() -> frozenset[str]:
    """The API verbs of the default (kitchen) domain: the EPIC-KITCHENS-100 verb class keys
    (a call's verb must be one; a domain's own are `Domain.verbs`)."""
    from dialog_agent.domains import kitchen_domain

    return kitchen_domain().verbs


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


class _VerbGrammar:
    """Every verb the grammar can write (a skill name): for calls read back from a store,
    which were checked against their domain's verbs when they were made."""

    _VERB = re.compile(r"[a-z][a-z0-9]*(?:-[a-z0-9]+)*")

    def __contains__(self, verb: object) -> bool:
        return isinstance(verb, str) and self._VERB.fullmatch(verb) is not None


ANY_VERB = _VerbGrammar()

# Lower case, but a name keeps the capitals the user wrote ("carry #, Maria").
_ARG_RE = re.compile(r"#?[A-Za-z0-9][A-Za-z0-9 '\-./&:]*|#")


def _parse_call(text: str, *, allow_bare_hash: bool, verbs: Container[str] | None = None) -> ApiCall:
    stripped = text.strip()
    verb, _, rest = stripped.partition(" ")
    if verb not in (verbs if verbs is not None else verb_classes()):
        raise TargetGrammarError(f"unknown verb {excerpt(verb)} in {excerpt(stripped)}")
    args = tuple(arg.strip() for arg in rest.split(","))
    if not rest.strip() or len(args) > 2 or any(not arg for arg in args):
        raise TargetGrammarError(f"an API call needs one or two arguments: {excerpt(stripped)}")
    for arg in args:
        if not _ARG_RE.fullmatch(arg) or (arg == "#" and not allow_bare_hash) or "  " in arg:
            raise TargetGrammarError(f"malformed argument {excerpt(arg)} in {excerpt(stripped)}")
    if sum(arg.startswith("#") for arg in args) > 1:
        raise TargetGrammarError(f"at most one '#' argument is allowed: {excerpt(stripped)}")
    return ApiCall(verb=verb, args=args)


def _response_patterns(
        responses: Mapping[str, str] | None = None) -> tuple[tuple[str, re.Pattern[str], tuple[str, ...]], ...]:
    """A regex per response template; placeholder groups become named captures."""
    if responses is None:
        return _default_response_patterns()
    return _patterns_of(tuple(responses.items()))


@lru_cache(maxsize=1)
def _default_response_patterns() -> tuple[tuple[str, re.Pattern[str], tuple[str, ...]], ...]:
    return _patterns_of(tuple(prompts.load("responses").items()))


@lru_cache(maxsize=8)
def _patterns_of(templates: tuple[tuple[str, str], ...]) -> tuple[tuple[str, re.Pattern[str], tuple[str, ...]], ...]:
    patterns = []
    for key, template in templates:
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


def parse_response(text: str, responses: Mapping[str, str] | None = None) -> Response | None:
    """Match one of the seven responses (of `responses`, default prompts/responses.yaml);
    None when `text` is none of them."""
    stripped = text.strip()
    for key, pattern, names in _response_patterns(responses):
        match = pattern.match(stripped)
        if match:
            slots = tuple(match.group(name) for name in names if name != "X_plural")
            return Response(key=key, text=stripped, slots=slots)
    return None


def parse_target(text: str, verbs: Container[str] | None = None,
                 responses: Mapping[str, str] | None = None) -> ApiCall | Response:
    """Validate a final NLU output (DESIGN §3). Raises TargetGrammarError when malformed.
    `verbs`: the API verbs of the domain (default: the kitchen's); `responses`: its
    response templates (default: prompts/responses.yaml)."""
    if text is None or not text.strip():
        raise TargetGrammarError("empty NLU output")
    response = parse_response(text, responses)
    if response is not None:
        return response
    return _parse_call(text, allow_bare_hash=False, verbs=verbs)


def parse_meaning(text: str, verbs: Container[str] | None = None) -> ApiCall:
    """Validate a model output in the meaning grammar (an API call where `#` may stand alone
    or carry the user's hint noun). Raises TargetGrammarError when malformed. `verbs`: the
    API verbs of the domain (default: the kitchen's)."""
    if text is None or not text.strip():
        raise TargetGrammarError("empty NLU output")
    return _parse_call(text, allow_bare_hash=True, verbs=verbs)
