"""Does a meaning fit the words it was read from? Checks used to pick among beam hypotheses.

A compact model trained on a CPU budget often has the right meaning in its beam but not on
top: it swaps the two arguments ("insert bowl, oatmeal" for "put the oatmeal into the
bowl"), puts the `#` on the wrong one ("insert bottle, #" for "put that bottle in the
fridge"), writes a bare `#` when nothing was said that refers to a pointed object, or copies
only part of a noun phrase. These facts of how people phrase requests (and of every sample
the generator writes) rule those out:

- order: the two arguments are said in the order of the call ("put X on Y", "bring X to Y",
  "fill X with Y", "cut this with the knife"; a bare `#` stands where "this"/"it" was said);
- deixis: a noun said with "this"/"that" is the pointed one, so no other argument is `#`;
- reference: a bare `#` needs a word that refers to what is pointed at ("this", "it", "that
  thing", "the object", "what I'm pointing at");
- nothing dropped: "to the kitchen", "into my bag" is an argument of its own;
- whole phrase: an argument is the whole noun phrase said, not part of it ("hair" of "the
  hair dryer", "mitt" of "the oven mitt", "cup" of "a cup of coffee");
- no overlap: the two arguments are different words ("carry cup of coffee, coffee");
- a room is no container: "put the box in the hall" is `put`, never `insert`;
- content: an argument names a thing, so it is never only pronouns, particles, request
  verbs or politeness ("put please", "take up", "carry bring", "put #, on"), never a
  direction ("the left", "in half"), and never the API verb itself ("water #water" for
  "could you water that");
- a thing, not a verb or a property: a word an article follows is the verb ("find" of
  "find my keys", "water" of "water the plants"), a word after "it's" says what something
  is ("dirty" of "it's dirty").

`misfit` returns the first rule a meaning breaks (None when it fits). The runtime takes the
best beam hypothesis that parses and fits; when none fits it falls back to the best one
that parses, so the checks can only re-order what the model proposed.

`whole_phrases` mends the errors the model makes most often on nouns it has seen rarely: it
copies the head of a compound and drops the modifier ("lid" of "the pot lid", "bread" of
"toast bread"), or copies only the article before a rare noun ("put the" for "put the
muffin"). The mended call is the same meaning with each such argument grown to the whole
phrase that was said; the runtime uses it only when it then fits.
"""
from __future__ import annotations

from dialog_agent.lexicon import Lexicon, lexicon_of
from dialog_agent.nlu_io import ApiCall
from dialog_agent.words import ARTICLES, DEICTIC_DETERMINERS, DETERMINERS, words

# Words that can stand for the pointed object on their own.
REFERRING_WORDS = frozenset({"this", "that", "these", "those", "it", "them", "one", "thing", "things",
                             "object", "objects", "item", "items", "pointing", "here", "there", "something"})
# Words that cannot make up an argument on their own.
NON_CONTENT = frozenset("""
i me my you your we us our it its this that these those them they he she him her here there
a an the some any one ones what which who and or but nor
up down on off in into onto out over to from with at by for of about inside under behind next near
bring give hand pass fetch get grab take pick put place carry move set leave lay want need like
would could will should must might please kindly thanks thank just now then first next
hey robot ok okay oh um uh so well try help go let's lets do be is are am was
away back aside around apart together again too also later soon right already instead anyway
quickly carefully gently slowly fast quick very bit little sir mate buddy dear
beside besides against below above between outside across along through toward towards past
front underneath atop beneath within
""".split())
# Prepositions that introduce a second object ("to the kitchen", "into my bag").
PLACE_PREPOSITIONS = frozenset({"to", "into", "onto", "in", "on", "inside", "under", "with", "from",
                                "beside", "behind", "near", "against"})
# Words a noun phrase follows: "the oven mitt", "pick up bread crumb", "open up slow cooker".
PHRASE_OPENERS = DETERMINERS | {"up", "down", "out", "off", "on", "in", "into", "onto", "from",
                                "with", "away", "over"}
# "to the left": a direction, not a place to take something to.
DIRECTIONS = frozenset({"left", "right", "side", "top", "bottom", "middle", "edge", "corner", "end", "way"})
# "to the left", "in half": never a thing on their own ("the side" of a pan may be).
NOT_THINGS = frozenset({"left", "right", "half", "halves"})
# "it's dirty": what follows says what something is, it names no thing.
COPULAS = frozenset({"is", "are", "was", "were", "it's", "that's", "they're", "looks", "seems"})


# The rules `whole_phrases` can mend: a short-copied argument.
MENDABLE = frozenset({"partial", "content"})


def _starts(span: list[str], utterance: list[str]) -> list[int]:
    n = len(span)
    return [i for i in range(len(utterance) - n + 1) if n and utterance[i : i + n] == span]


def _content(word: str) -> bool:
    return word not in NON_CONTENT and word not in DETERMINERS and word[0].isalnum()


def _cut_short(start: int, length: int, said: list[str]) -> bool:
    """Is the span at `start` only part of its noun phrase? "hair" of "the hair dryer" (a
    noun follows), "mitt" of "the oven mitt", "bag" of "the toast bread bag" (modifiers sit
    between the phrase's opening word and the span)."""
    return _whole_span(start, length, said) != (start, start + length)


def _of_phrase_end(end: int, said: list[str]) -> int:
    """Where "of ..." after a span ends: "a cup" + "of coffee", "a slice" + "of pizza"
    (`end` when no "of" and noun follow)."""
    if end + 1 < len(said) and said[end] == "of" and _content(said[end + 1]):
        end += 1
        while end < len(said) and _content(said[end]):
            end += 1
    return end


def _modifiers_from(start: int, said: list[str]) -> int:
    """Where the modifiers before the span at `start` begin, when a phrase's opening word
    precedes them ("the toast bread bag": at "toast"); `start` when none do (in "squeeze
    lemon juice" nothing opens the phrase, and "squeeze" may be the verb)."""
    first = start
    while first >= 1 and _content(said[first - 1]):
        first -= 1
    return first if first >= 1 and said[first - 1] in PHRASE_OPENERS else start


def _whole_span(start: int, length: int, said: list[str]) -> tuple[int, int]:
    """The whole noun phrase around a cut-short span, as (start, end): the nouns that follow
    ("hair" -> "hair dryer") and the modifiers before ("mitt" -> "oven mitt")."""
    end = start + length
    while end < len(said) and _content(said[end]):
        end += 1
    return _modifiers_from(start, said), _of_phrase_end(end, said)


def whole_phrases(call: ApiCall, utterance: str) -> ApiCall | None:
    """`call` with every argument that is only part of its noun phrase grown to the whole
    phrase ("carry lid, hallway" for "carry the pot lid to the hallway" -> "carry pot lid,
    hallway"), and every argument that is only the article moved to the noun phrase it opens
    ("put the" for "put the muffin now" -> "put muffin": a word the model has rarely seen
    is hard to copy); None when nothing needs mending (or a cut-short one is said twice)."""
    said = words(utterance, breaks=True)
    args = list(call.args)
    changed = False
    for k, arg in enumerate(call.args):
        span = words(arg.lstrip("#"))
        where = _starts(span, said)
        if not span or not where:
            continue
        if all(w in ARTICLES for w in span):  # "put the" for "put the muffin": the noun after it
            noun = where[0] + len(span)
            if len(where) > 1 or noun >= len(said) or not _content(said[noun]):
                continue
            first, end = _whole_span(noun, 1, said)
        else:
            if not (_content(span[0]) and _content(span[-1])) or not all(_cut_short(s, len(span), said) for s in where):
                continue  # only a noun phrase grows: "for" of "wash the side for me" is none
            if len(where) > 1:
                return None  # which of the two phrases was meant is not ours to guess
            first, end = _whole_span(where[0], len(span), said)
        args[k] = ("#" if arg.startswith("#") else "") + " ".join(said[first:end])
        changed = True
    return ApiCall(call.verb, tuple(args)) if changed else None


# Words for the object of a verb said just before them ("chuck this", "bin it").
OBJECT_WORDS = DEICTIC_DETERMINERS | {"it", "them"}


def _is_verb_or_predicate(start: int, length: int, said: list[str]) -> bool:
    """Is the span said as a verb ("find" of "find my keys", "water" of "water the plants": an
    article follows; "chuck" of "chuck this", "bin" of "bin it": a deictic or pronoun follows a
    word no determiner introduces, unlike "the cup that is red") or as what something is
    ("dirty" of "it's dirty")?"""
    end = start + length
    if end < len(said) and said[end] in ARTICLES:
        return True
    if length == 1 and end < len(said) and said[end] in OBJECT_WORDS \
            and not (start >= 1 and said[start - 1] in DETERMINERS):
        return True
    return start >= 1 and said[start - 1] in COPULAS


def _dropped(span: list[str], found: list[int], said: list[str], lexicon: Lexicon) -> bool:
    """A one-argument call for "bring the cup to the kitchen": a preposition + determiner +
    noun ("to the kitchen", "into my bag") that no argument covers is a dropped argument.
    `found`: where `span` was said."""
    covered = {i for s in found for i in range(s, s + len(span))}
    for i in range(len(said) - 2):
        if not span and said[i + 1] in DEICTIC_DETERMINERS:
            continue  # "turn on this plant": the bare `#` is that phrase
        if said[i + 2] in DIRECTIONS:
            continue  # "move this a bit to the left": a direction, not a place argument
        if said[i] in PLACE_PREPOSITIONS and said[i + 1] in DETERMINERS and _content(said[i + 2]) \
                and said[i + 2] not in REFERRING_WORDS and not lexicon.is_generic_reference(said[i + 2]) \
                and i + 2 not in covered:
            return True
    return False


def _referring(said: list[str]) -> list[int]:
    """Where a bare `#` may have been said: the positions of referring words."""
    return [i for i, w in enumerate(said) if w in REFERRING_WORDS]


def _deictic_before(start: int, utterance: list[str]) -> bool:
    """Is the span said with a deictic determiner: "that bottle", "this here bottle"? (In
    "that red bottle" the adjective belongs to the span the model copies.)"""
    i = start - 1
    while i >= 0 and utterance[i] in ("here", "there"):
        i -= 1
    return i >= 0 and utterance[i] in DEICTIC_DETERMINERS


def misfit(call: ApiCall, utterance: str, lexicon: Lexicon | None = None) -> str | None:
    """The first rule `call` breaks for `utterance` ("content", "partial", "not a thing",
    "overlap", "room", "dropped", "order", "deixis", "reference"), or None. `lexicon`: the
    domain's rooms and generic words (default: the kitchen's)."""
    lexicon = lexicon if lexicon is not None else lexicon_of()
    said = words(utterance, breaks=True)
    spans = [words(arg.lstrip("#")) for arg in call.args]
    for span in spans:
        if span and (all(w in NON_CONTENT for w in span) or " ".join(span) == call.verb):
            return "content"
    found = [_starts(span, said) for span in spans]
    for span, where in zip(spans, found):
        if span and all(w in NOT_THINGS for w in span):
            return "content"
        if where and all(_cut_short(s, len(span), said) for s in where):
            return "partial"
        if where and all(_is_verb_or_predicate(s, len(span), said) for s in where):
            return "not a thing"
    if len(call.args) == 2 and found[0] and found[1] and not any(
            a + len(spans[0]) <= b or b + len(spans[1]) <= a for a in found[0] for b in found[1]):
        return "overlap"
    if call.verb == "insert" and len(call.args) == 2 and lexicon.is_room(call.args[1].lstrip("#")):
        return "room"
    if len(call.args) == 1 and _dropped(spans[0], found[0], said, lexicon):
        return "dropped"
    starts = [where if span else _referring(said) for span, where in zip(spans, found)]
    if len(call.args) == 2 and starts[0] and starts[1]:
        if min(starts[0]) >= max(starts[1]):
            return "order"
    slot = call.grounded_index
    deictic = [any(_deictic_before(s, said) for s in found) for found in starts]
    if slot is not None and len(call.args) == 2:
        other = 1 - slot
        if deictic[other] and not (spans[slot] and deictic[slot]):
            return "deixis"
    if slot is not None and not spans[slot]:
        if not REFERRING_WORDS.intersection(said) and not _says_generic(said, lexicon):
            return "reference"
    return None


def _says_generic(said: list[str], lexicon: Lexicon) -> bool:
    """"the drink", "the kitchen tool": a category word refers to the pointed object too."""
    return any(lexicon.is_generic_reference(" ".join(said[i : i + n])) for n in (1, 2, 3) for i in range(len(said) - n + 1))

