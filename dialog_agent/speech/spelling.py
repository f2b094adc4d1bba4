"""How the recognizer spells a request: lower case words, no punctuation ("Hand me that!"
-> hand, me, that), the one spelling the language model, WER and transcripts share."""
from __future__ import annotations

import re

WORD = re.compile(r"[a-z]+(?:'[a-z]+)?")


def words_of(text: str) -> list[str]:
    """The words of a request as the recognizer spells them: lower case, no punctuation."""
    return WORD.findall(text.lower())
