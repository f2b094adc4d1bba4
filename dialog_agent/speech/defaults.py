"""The speech defaults, in one light module (no numpy, no libraries) so the chat options
and the command line can name them without loading the speech stack."""
from __future__ import annotations

# The klatt variant of eSpeak's voice: the one of the voices tried on generated validation
# requests (docs/speech.md) that the en-us acoustic model understands best.
DEFAULT_VOICE = "en-us+klatt"
DEFAULT_WPM = 160  # espeak's default is 175; a robot that speaks a little slower is clearer
# A transcript with a word whose posterior is below this is asked again, not acted on
# (docs/speech.md: chosen on generated validation requests, where at least half of the
# transcripts it flags lead the NLU to a wrong reading).
MIN_CONFIDENCE = 0.1
# After this many unsure readings in a row the chat asks "Did you say ...?" of the last one
# instead of asking for it again: a "yes" acts on it (a right reading stopped by the gate is
# not lost), a "no" asks again.
CONFIRM_AFTER_UNSURE = 2
