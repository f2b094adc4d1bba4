"""The NLU: `p | objects | utterance` in, a meaning rendered into an API call or clarification out.

What ships by default is a frozen pretrained MiniLM encoder (all-MiniLM-L6-v2, from a pinned
wheel) with a small pointer decoder that copies argument spans of the utterance
(`nlu.minilm`); the alternative is a compact T5 trained from scratch (`nlu.t5`). Both write
beam hypotheses that `nlu.ranking` parses, checks against the words and grounds; `nlu.loading.load_nlu`
picks the kind from a model directory's card.
"""
