"""The embedded default NLU checkpoint (see model_card.json); `load_nlu()` reads it."""
