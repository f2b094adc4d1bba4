"""Pronunciations for words the CMU dictionary lacks ("courgette", "ramekin", a label a
detector reports): eSpeak's phonemes for the word, mapped to the CMU phone set the
pocketsphinx en-us acoustic model knows.
"""
from __future__ import annotations

import re

from dialog_agent.speech.espeak import espeak

# eSpeak (en-us) phoneme name -> CMU phones. Stress and syllable marks are dropped first.
ESPEAK_TO_CMU: dict[str, str] = {
    "a": "AE", "aa": "AE", "a#": "AH", "A": "AA", "A:": "AA", "A@": "AA R", "A@r": "AA R",
    "aI": "AY", "aI@": "AY ER", "aI3": "AY ER", "aU": "AW", "aU@": "AW ER",
    "@": "AH", "@2": "AH", "@5": "AH", "@-": "AH", "@L": "AH L", "@r": "ER", "3": "ER", "3:": "ER",
    "e": "EH", "E": "EH", "E2": "EH", "e@": "EH R", "eI": "EY",
    "i": "IY", "i:": "IY", "I": "IH", "I2": "IH", "I#": "IH", "i@": "IH R", "i@3": "IH R",
    "O": "AO", "O:": "AO", "O2": "AO", "O@": "AO R", "o@": "AO R", "oU": "OW", "OI": "OY",
    "0": "AA", "U": "UH", "U@": "UH R", "u:": "UW", "V": "AH",
    "p": "P", "b": "B", "t": "T", "t#": "T", "t2": "T", "d": "D", "d#": "D", "d2": "D",
    "k": "K", "g": "G", "x": "K", "f": "F", "v": "V", "T": "TH", "D": "DH",
    "s": "S", "s2": "S", "z": "Z", "z2": "Z", "S": "SH", "Z": "ZH", "h": "HH",
    "m": "M", "m-": "M", "n": "N", "n-": "N", "N": "NG", "l": "L", "l-": "L",
    "r": "R", "r-": "R", "j": "Y", "w": "W", "tS": "CH", "dZ": "JH", "?": "",
}
_MARKS = re.compile(r"[',%=;|]")


def cmu_phones(espeak_names: list[str]) -> list[str]:
    """CMU phones for eSpeak phoneme names; a name without a mapping is left out (a rare
    foreign sound: the rest of the word still matches)."""
    phones: list[str] = []
    for name in espeak_names:
        mapped = ESPEAK_TO_CMU.get(_MARKS.sub("", name))
        if mapped:
            phones += mapped.split()
    return phones


def pronounce(word: str) -> str:
    """A CMU-phone pronunciation of `word` ("" when eSpeak gives none)."""
    return " ".join(cmu_phones(espeak().phonemes(word)))
