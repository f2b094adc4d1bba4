"""Every document reference resolves: "DESIGN §N" citations, links between the Markdown
files, and the .md files that code and docs name."""
from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
DESIGN = REPO / "docs" / "DESIGN.md"
TEXT_SUFFIXES = {".py", ".md", ".yaml", ".yml", ".toml", ".txt", ".json"}


def tracked_text_files() -> list[Path]:
    if shutil.which("git") is None or not (REPO / ".git").exists():
        pytest.skip("needs a git checkout to list the project's files")
    listed = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True,
                            check=True).stdout.splitlines()
    return [REPO / name for name in listed
            if Path(name).suffix in TEXT_SUFFIXES and not name.startswith("dialog_agent/data/epic/")
            and (REPO / name).is_file()]


def slug(heading: str) -> str:
    """The anchor GitHub gives a Markdown heading."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def headings(path: Path) -> list[str]:
    return [line.lstrip("#").strip() for line in path.read_text(encoding="utf-8").splitlines()
            if line.startswith("#")]


def design_sections() -> set[str]:
    """"3", "3.1", ... from headings such as "## 3. NLU output" and "### 3.1 Target strings"."""
    found = set()
    for heading in headings(DESIGN):
        match = re.match(r"(\d+(?:\.\d+)?)\.?\s", heading)
        if match:
            found.add(match.group(1))
    return found


def test_every_design_citation_names_a_section():
    sections = design_sections()
    assert {"2", "3", "4", "5", "6", "7", "3.3"} <= sections
    cited: dict[str, set[str]] = {}
    for path in tracked_text_files():
        text = path.read_text(encoding="utf-8")
        for match in re.finditer(r"DESIGN(?:\.md)? ((?:§\d+(?:\.\d+)?(?:[-/,] ?)?)+)", text):
            for number in re.findall(r"\d+(?:\.\d+)?", match.group(1)):
                cited.setdefault(number, set()).add(path.relative_to(REPO).as_posix())
        if path in (DESIGN, Path(__file__).resolve()):
            continue  # DESIGN.md cites its own sections as "§N"
        for match in re.finditer(r"\(§(\d+)\)", text):  # elsewhere, a bare "(§6)" names no document
            cited.setdefault(f"bare §{match.group(1)}", set()).add(path.relative_to(REPO).as_posix())
    assert len(cited) >= 5
    missing = {number: sorted(files) for number, files in cited.items() if number not in sections}
    assert missing == {}


def test_markdown_links_resolve():
    broken = []
    for path in tracked_text_files():
        if path.suffix != ".md":
            continue
        for target in re.findall(r"\]\(([^)\s]+)\)", path.read_text(encoding="utf-8")):
            if re.match(r"[a-z]+:", target):
                continue  # a web link
            file_part, _, anchor = target.partition("#")
            linked = (path.parent / file_part).resolve() if file_part else path
            if not linked.exists():
                broken.append(f"{path.relative_to(REPO)}: {target} (no such file)")
            elif anchor and linked.suffix == ".md" and anchor not in {slug(h) for h in headings(linked)}:
                broken.append(f"{path.relative_to(REPO)}: {target} (no such heading)")
    assert broken == []


def test_named_markdown_files_exist():
    missing = []
    for path in tracked_text_files():
        for name in set(re.findall(r"[\w./-]*\b[\w-]+\.md\b", path.read_text(encoding="utf-8"))):
            name = name.lstrip("./")
            candidates = [REPO / name, path.parent / name, REPO / "docs" / name]
            if not any(candidate.is_file() for candidate in candidates):
                missing.append(f"{path.relative_to(REPO)}: {name}")
    assert missing == []
