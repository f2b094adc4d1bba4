"""The interface the dialog manager uses to call an NLU (T5 model, or a stub in tests)."""
from __future__ import annotations

from typing import Protocol, Sequence


class NLU(Protocol):
    def predict(self, sources: Sequence[str], *, num_beams: int = 4) -> list[str]:
        """Final target strings (DESIGN §3), one per source string, grammar-checked."""
        ...
