"""`dialog-agent predict` on hostile stdin (a real file, read as bytes like a pipe): one
output line per input line, only grammatical targets, bounded error lines."""
import sys

from cli.main import main
from dialog_agent.nlu_io import parse_target


def test_hostile_lines_stay_aligned_and_never_reach_the_output(tmp_path, monkeypatch, capsys):
    lines = [
        "\ufeffyes | cup | bring me that".encode(),
        b"yes | cup'; DROP TABLE turns;-- | bring that",
        b"yes | {X} | put it in",
        b"yes | c\x00up | bring that",
        b"yes | #cup | bring that",
        b"yes | cup | " + b"a" * 3_000_000,
        b"no | | wash the kn\xffife",
        b"yes | cup | bring\r",
    ]
    source = tmp_path / "in.txt"
    source.write_bytes(b"\n".join(lines) + b"\n")
    with source.open("rb") as stdin:
        monkeypatch.setattr(sys, "stdin", stdin)
        code = main(["predict", "--threads", "1"])
    captured = capsys.readouterr()
    outputs = captured.out.split("\n")[:-1]
    assert code == 1 and len(outputs) == len(lines)
    assert outputs[0] == "carry #cup"  # the BOM is ignored
    assert outputs[1:6] == [""] * 5
    for output in outputs:
        if output:
            parse_target(output)
    errors = captured.err.splitlines()
    assert [e.split(":")[1].strip() for e in errors[:5]] == ["line 2", "line 3", "line 4", "line 5", "line 6"]
    assert "cannot be part of an API call" in errors[0] and "longer than" in errors[4]
    assert max(len(e) for e in errors) < 300
