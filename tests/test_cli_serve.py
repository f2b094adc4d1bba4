"""`dialog-agent serve` refuses what it must, in one line, before loading any model."""
from __future__ import annotations

import socket

import pytest

from cli.main import main
from dialog_agent.serve.security import BindRefused, check_bind


def _fails(capsys, *argv: str) -> str:
    assert main(["serve", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0 and "Traceback" not in err
    return err


def test_a_non_loopback_bind_without_token_is_refused(capsys, monkeypatch):
    monkeypatch.delenv("DIALOG_AGENT_TOKEN", raising=False)
    err = _fails(capsys, "--host", "0.0.0.0", "--port", "0")
    assert "--host 0.0.0.0" in err and "--token" in err


def test_loopback_addresses_need_no_token_and_others_do():
    for host in ("127.0.0.1", "127.0.0.2", "::1", "localhost"):
        check_bind(host, None)
    check_bind("0.0.0.0", "a-long-token")
    with pytest.raises(BindRefused):
        check_bind("192.168.1.5", None)


def test_a_short_token_is_refused(capsys):
    assert "--token" in _fails(capsys, "--token", "abc", "--port", "0")


def test_a_taken_port_is_one_line(capsys):
    taken = socket.socket()
    taken.bind(("127.0.0.1", 0))
    taken.listen(1)
    try:
        port = taken.getsockname()[1]
        assert f"cannot listen on 127.0.0.1:{port}" in _fails(capsys, "--port", str(port))
    finally:
        taken.close()


def test_a_store_in_a_missing_folder_is_one_line(capsys, tmp_path):
    err = _fails(capsys, "--port", "0", "--store", str(tmp_path / "nope" / "x.db"))
    assert "--store" in err and "does not exist" in err


def test_bench_serve_needs_two_clients(capsys):
    assert main(["bench", "serve", "--clients", "1"]) == 2
    assert "--clients" in capsys.readouterr().err
