"""Perception providers: where pointing candidates come from (scene file, timeline, video)."""
