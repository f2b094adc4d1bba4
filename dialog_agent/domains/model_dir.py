"""A trained model directory carries its domain: the domain file (and the files it names)
copied under `domain/`, or the name of a shipped domain, and its sha256 in the card, so
`predict`, `chat`, `test` and `serve` load the NLU and its domain from one directory.

A card without a `domain` entry (the models trained before domains) is the kitchen's.
"""
from __future__ import annotations

import shutil
from pathlib import Path
from typing import Any

from dialog_agent.domains.loader import SHIPPED_DIR, DomainError, is_shipped, load_domain, shipped_domains
from dialog_agent.domains.model import Domain

DOMAIN_SUBDIR = "domain"
CARD_KEY = "domain"
MODEL_SUBDIR = "model"  # a shipped domain's trained model: dialog_agent/domains/<name>/model/
SCENES_SUBDIR = "scenes"  # a domain's demo scenes, beside its domain file (dialog_agent.scenes)
SCENE_SUFFIXES = (".json", ".png", ".jpg", ".jpeg")


def card_entry(domain: Domain) -> dict[str, Any]:
    """What a model card says of its domain."""
    entry: dict[str, Any] = {"name": domain.name, "sha256": domain.sha256, "verbs": sorted(domain.verbs)}
    if is_shipped(domain):
        entry["shipped"] = True
    else:
        entry["file"] = f"{DOMAIN_SUBDIR}/{domain.path.name}"
    return entry


def travelling_files(domain: Domain) -> list[tuple[Path, Path]]:
    """(file, path relative to the domain file's folder) of each file a model carries (none
    for a shipped domain). Raises DomainError for a file outside that folder."""
    if is_shipped(domain):
        return []
    home = domain.path.parent.resolve()
    out = []
    for path in domain.files:
        try:
            out.append((path, path.resolve().relative_to(home)))
        except ValueError:
            raise DomainError(f"{path}: a file of the domain must be in the domain file's folder "
                              f"({home}) to travel with the model") from None
    return out


def copy_domain(domain: Domain, out: Path) -> dict[str, Any]:
    """Copy a domain's files into `out/domain/` (a shipped domain is named, not copied) and
    return the card entry. Raises DomainError for a file that is not beside the domain file."""
    target = Path(out) / DOMAIN_SUBDIR
    files = travelling_files(domain)
    for path, relative in files:
        (target / relative).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, target / relative)
    scenes = domain.path.parent / SCENES_SUBDIR
    if files and scenes.is_dir():  # its demo scenes and their pictures travel too (not hashed)
        for path in sorted(scenes.iterdir()):
            if path.is_file() and path.suffix.lower() in SCENE_SUFFIXES:
                (target / SCENES_SUBDIR).mkdir(parents=True, exist_ok=True)
                shutil.copyfile(path, target / SCENES_SUBDIR / path.name)
    return card_entry(domain)


def model_domain(directory: Path, card: dict[str, Any]) -> Domain:
    """The domain a model directory was trained for (the kitchen when its card names none).
    Raises DomainError when the copied files do not match the card's sha256."""
    entry = card.get(CARD_KEY)
    if entry is None:
        return load_domain(None)
    if not isinstance(entry, dict) or not isinstance(entry.get("name"), str):
        raise DomainError(f"{directory}: model card: domain must be a mapping with a name")
    if entry.get("shipped"):
        return load_domain(entry["name"])
    domain = load_domain(Path(directory) / str(entry.get("file", f"{DOMAIN_SUBDIR}/domain.yaml")))
    if entry.get("sha256") not in (None, domain.sha256):
        raise DomainError(f"{directory}: the domain files under {DOMAIN_SUBDIR}/ are not the ones the "
                          "model was trained with (sha256 differs from the card)")
    return domain


def check_fits(domain: Domain, card: dict[str, Any], directory: Path) -> None:
    """A domain given beside a model (`--domain`) must have the model's verbs."""
    entry = card.get(CARD_KEY)
    verbs = entry.get("verbs") if isinstance(entry, dict) else None
    if verbs is None:
        verbs = sorted(load_domain(None).verbs) if entry is None else None
    if verbs is not None and sorted(domain.verbs) != sorted(verbs):
        missing = sorted(set(domain.verbs) ^ set(verbs))
        raise DomainError(f"the domain {domain.name} does not fit the model in {directory}: the skills "
                          f"differ from the verbs it was trained on ({', '.join(missing[:5])})")


def shipped_model_dir(name: str) -> Path | None:
    """The trained model a shipped domain ships in its folder, if any."""
    folder = SHIPPED_DIR / name / MODEL_SUBDIR
    return folder if name in shipped_domains() and folder.is_dir() else None
