"""Clarifiers: filter pointing candidates by a clarification utterance ("the green one")."""
