"""The NLU: a T5 model that maps `p | objects | utterance` to a meaning, rendered by code."""
