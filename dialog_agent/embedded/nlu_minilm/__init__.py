"""The MiniLM NLU (frozen all-MiniLM-L6-v2 from the pinned wheel + a trained pointer decoder).

Select it with `--model dialog_agent/embedded/nlu_minilm` (needs the `encoder` extra); the
scratch T5 in `../nlu/` stays the default. See model_card.json.
"""
