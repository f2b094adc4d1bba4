"""The default NLU kind: the frozen MiniLM encoder of a pinned wheel + a pointer decoder
that copies spans of the utterance."""
