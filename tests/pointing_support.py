"""Shared helpers for the pointing tests: noise-free synthetic sequences."""
from dialog_agent.perception.video.synthetic import NoiseConfig, generate

CLEAN = NoiseConfig(
    body_sigma=0.0, hand_sigma=0.0, aim_sigma_deg=0.0, finger_sigma_deg=0.0, wrist_sigma_deg=0.0,
    low_confidence_p=0.0, hand_dropout_p=0.0, box_sigma=0.0, box_miss_p=0.0,
    same_line_p=0.0, near_line_p=0.0, same_label_p=0.0,
)


def clean_pointing(n: int = 6, seed: int = 5):
    return [s for s in generate(n, seed=seed, non_pointing=0, noise=CLEAN)]


def clean_non_pointing(count: int = 10, seed: int = 5):
    return generate(0, seed=seed, non_pointing=count, noise=CLEAN)
