"""One entry point: a command builds only its own parser, and `--help` still lists them all."""
import argparse

import pytest

from cli.main import COMMAND_MODULES, build_parser, command_name, main


def _commands(parser: argparse.ArgumentParser) -> set[str]:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return set(action.choices)


@pytest.mark.parametrize("module", COMMAND_MODULES)
def test_a_command_builds_only_the_parser_of_its_own_module(module):
    assert _commands(build_parser([command_name(module), "--help"])) == {command_name(module)}


def test_help_lists_every_command(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    text = capsys.readouterr().out
    assert all(command_name(module) in text for module in COMMAND_MODULES)
    assert _commands(build_parser(["no-such-command"])) == {command_name(m) for m in COMMAND_MODULES}
