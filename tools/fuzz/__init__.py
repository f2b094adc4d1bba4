"""Seeded fuzzers of every reader, the chat's input and the command-line flags (dev only).

    python -m tools.fuzz readers|predict|stories|scenes|models|flags|chat|store-faults [--count N] [--seed S]
"""
