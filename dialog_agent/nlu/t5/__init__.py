"""The scratch T5 NLU (the alternative model kind): checkpoint files, SentencePiece ids,
span constraints and the fast decoder."""
