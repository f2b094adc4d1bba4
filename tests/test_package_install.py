"""The package works when installed, not only in this folder layout.

A wheel is built from a copy of the working tree and installed into an empty folder; a
fresh Python, started outside the repository with only that folder on its path, must find
every data file (EPIC narrations and their licence, YAML, prompts, scenes, the embedded
model) and use it: generate a few samples, load a scene, read the model's card and weights
(decoding itself is tested elsewhere; torch would add seconds here).
"""
from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from cli.main import main
from dialog_agent import __version__

REPO = Path(__file__).resolve().parents[1]
JUNK = shutil.ignore_patterns(".git", "build", "dist", "*.egg-info", "__pycache__", "*.pyc",
                              ".pytest_cache", "runs", ".venv")

INSTALLED_CHECK = r"""
import sys
from pathlib import Path

target = Path(sys.argv[1]).resolve()
import dialog_agent, nlu_data, prompts
from dialog_agent.paths import EMBEDDED_NLU_DIR, epic_dir
for module in (dialog_agent, nlu_data, prompts):
    assert Path(module.__file__).resolve().is_relative_to(target), module.__file__
assert epic_dir().resolve().is_relative_to(target), epic_dir()
assert (epic_dir() / "LICENSE.txt").is_file()

from nlu_data.generate import generate_split
samples = generate_split(epic_dir(), "validation", 20, seed=0)
assert len(samples) == 20 and all(s.target for s in samples)

from prompts import sentence
assert sentence("responses", "which_one_class", A="cup")

from dialog_agent.perception.scene_file import load_scene
from dialog_agent.scenes import demo_scene_path, list_demo_scenes
assert list_demo_scenes() and load_scene(demo_scene_path("two_cups"))

from safetensors import safe_open
from dialog_agent.nlu.t5.checkpoint import read_card
assert EMBEDDED_NLU_DIR.resolve().is_relative_to(target)
assert read_card(EMBEDDED_NLU_DIR)["target_field"] == "meaning"
assert (EMBEDDED_NLU_DIR / "spiece.model").stat().st_size > 0
with safe_open(str(EMBEDDED_NLU_DIR / "model.safetensors"), framework="numpy") as weights:
    print(len(list(weights.keys())) > 0)
"""


def package_dirs() -> list[str]:
    """The top-level packages pyproject ships ("dialog_agent*" -> "dialog_agent")."""
    text = (REPO / "pyproject.toml").read_text(encoding="utf-8")
    try:
        import tomllib
    except ImportError:  # Python 3.10: read the one line
        include = re.search(r"^include = \[(.*)\]$", text, re.M).group(1)
        names = [name.strip().strip('"') for name in include.split(",")]
    else:
        names = tomllib.loads(text)["tool"]["setuptools"]["packages"]["find"]["include"]
    return [name.rstrip("*") for name in names]


def tracked_package_files() -> set[str]:
    """Every file git tracks inside a shipped package: each one belongs in the wheel."""
    listed = subprocess.run(["git", "ls-files", "--", *package_dirs()], cwd=REPO,
                            capture_output=True, text=True, check=True).stdout
    return {line for line in listed.splitlines() if line}


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> tuple[Path, Path]:
    """(wheel file, folder it is installed in)."""
    if shutil.which("git") is None or not (REPO / ".git").exists():
        pytest.skip("needs a git checkout to know which files the package holds")
    root = tmp_path_factory.mktemp("package")
    source = root / "source"
    shutil.copytree(REPO, source, ignore=JUNK)  # build/ and egg-info land in the copy
    # the installed setuptools builds it offline; without one, pip fetches it (build isolation)
    isolation = [] if importlib.util.find_spec("setuptools") is None else ["--no-build-isolation"]
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", *isolation, "-q",
                            "-w", str(root / "dist"), "."], cwd=source, capture_output=True, text=True)
    assert built.returncode == 0, built.stderr[-2000:]
    wheel = next((root / "dist").glob("dialog_agent-*.whl"))
    target = root / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--no-compile", "-q",
                    "--target", str(target), str(wheel)], check=True, capture_output=True)
    return wheel, target


def test_the_wheel_holds_every_file_of_its_packages(installed):
    wheel, _ = installed
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = tracked_package_files()
    for must in ("dialog_agent/data/epic/train_narrations.csv", "dialog_agent/data/epic/LICENSE.txt",
                 "dialog_agent/domains/kitchen/domain.yaml",
                 "dialog_agent/embedded/nlu/model.safetensors", "prompts/responses.yaml",
                 "nlu_data/language.yaml"):
        assert must in expected, must
    assert sorted(expected - names) == []


def test_the_wheel_holds_no_fuzzing_or_test_code(installed):
    wheel, _ = installed
    names = zipfile.ZipFile(wheel).namelist()
    top = {name.split("/")[0] for name in names}
    assert not top & {"tools", "tests", "scripts", "testsets"}, sorted(top)
    dev_only = [name for name in names
                if re.search(r"fuzz|store_faults|chat_child|(^|/)(test_|conftest)", name)]
    assert dev_only == []


def test_the_installed_package_runs_from_outside_the_repository(installed, tmp_path):
    _, target = installed
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["PYTHONPATH"] = str(target)
    done = subprocess.run([sys.executable, "-c", INSTALLED_CHECK, str(target)], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip() == "True"


def test_version_flag(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.strip() == f"dialog-agent {__version__}"
