"""The last touches of a sample: fillers, casing, punctuation, typing noise, and how the
source line `p | objects | utterance` is spaced (people and scripts write it differently)."""
from __future__ import annotations

import random
import re
from typing import TYPE_CHECKING, Any

from dialog_agent.nlu_io import ApiCall, parse_meaning
from dialog_agent.spelling import corrected_word
from nlu_data.language import language
from nlu_data.noise import random_capitals, typo

if TYPE_CHECKING:
    from dialog_agent.domains import Domain


class Surface:
    """Styles an utterance and writes the source line, drawn from one rng."""

    def __init__(self, knob_set: dict[str, Any] | None = None, domain: "Domain | None" = None) -> None:
        from dialog_agent.domains import load_domain

        self.domain = load_domain(domain)
        self.verbs = self.domain.verbs
        self.lang = language(self.domain)
        knob_set = knob_set if knob_set is not None else self.lang["knobs"]
        self.knobs = knob_set["surface"]
        self.shares = knob_set["capabilities"]

    def style(self, text: str, question: bool, rng: random.Random) -> str:
        """Fillers, casing and punctuation as people type or speech recognition writes."""
        k = self.knobs
        if rng.random() < k["filler_before"]:
            filler = rng.choice(self.lang["fillers_pre"])
            if not text.lower().startswith(filler.strip(" ,").lower()):  # no "okay, okay, now"
                text = filler + text
        if rng.random() < k["filler_after"]:
            filler = rng.choice(self.lang["fillers_post"])
            if not text.endswith(filler.strip(" ,")):  # no "now now"
                text = text + filler
        r = rng.random()
        if r < k["lower_case_below"]:  # ASR-like
            return text.lower().replace(",", "")
        end = "?" if question and rng.random() < k["question_mark"] else rng.choice(self.lang["statement_ends"])
        if r < k["capitalised_below"]:
            text = text[0].upper() + text[1:]
        elif r < k["capital_i_below"]:
            text = text.replace(" i ", " I ")
        return text + end

    def source(self, pointing: bool, labels: list[str], utterance: str, rng: random.Random) -> str:
        """The source line, mostly `yes | cup, bowl | ...`, now and then spaced otherwise."""
        k = self.knobs
        flag = "yes" if pointing else "no"
        r = rng.random()
        if not labels:
            middle = " , " if r < k["empty_labels_comma"] else "  "
            return f"{flag} |{middle}| {utterance}"
        joined = ", ".join(labels)
        if r < k["trailing_comma_below"]:
            return f"{flag} | {joined}, | {utterance}"
        if r < k["no_outer_spaces_below"]:
            return f"{flag} |{joined}| {utterance}"
        if r < k["no_spaces_below"]:
            return f"{flag}|{','.join(labels)}|{utterance}"
        if r < k["double_spaces_below"]:
            return f"{flag} |  {joined} |  {utterance}"
        return f"{flag} | {joined} | {utterance}"

    def noise(self, utterance: str, meaning: str, hint: str | None, rng: random.Random,
              used: list[str]) -> tuple[str, str]:
        """Typing slips and random capitals on a small share of samples; returns the
        utterance and the meaning. A slip in a word of an argument (`noun_typo`) is copied
        into the meaning (the model copies what was typed; `decide` reads the noun meant),
        and only made where `spelling` can tell the noun back; other slips spare the
        arguments (and the hint)."""
        share = self.shares["noun_typo"]
        if share and rng.random() < share:
            slipped = noun_slip(utterance, meaning, rng, self.domain)
            if slipped is not None:
                utterance, meaning = slipped
                used.append("noun_typo")
        if rng.random() < self.shares["typo"]:
            args = [a.lstrip("#") for a in parse_meaning(meaning, self.verbs).args] + [hint or ""]
            slipped = typo(utterance, {w for a in args for w in a.lower().split()}, rng)
            if slipped is not None:
                utterance = slipped
                used.append("typo")
        if rng.random() < self.shares["casing"]:
            utterance = random_capitals(utterance, rng)
            used.append("casing")
        return utterance, meaning


def noun_slip(utterance: str, meaning: str, rng: random.Random,
              domain: "Domain | None" = None) -> tuple[str, str] | None:
    """One slip in one word of an argument, in the utterance and the meaning alike; None
    when no word can take one that `spelling.corrected_word` reads back."""
    call = parse_meaning(meaning, domain.verbs if domain is not None else None)
    words = sorted({w for a in call.args for w in a.lstrip("#").split() if len(w) >= 4 and w.isalpha() and w.islower()})
    if not words:
        return None
    word = rng.choice(words)
    slipped = typo(word, set(), rng)
    if slipped is None or corrected_word(slipped, domain) != word:
        return None
    pattern = re.compile(rf"\b{re.escape(word)}\b")
    args = tuple(pattern.sub(slipped, a) for a in call.args)
    return pattern.sub(slipped, utterance), ApiCall(call.verb, args).format()
