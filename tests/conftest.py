"""Shared fixtures: a throwaway PostgreSQL cluster, one per test session (tests/pg_cluster.py).

`postgres_cluster` starts it on first use and exports the URL of its database
`dialog_agent_test` to child processes as DIALOG_AGENT_TEST_PG; `postgres_url` is a fresh,
empty database for one test. Without PostgreSQL binaries those tests are skipped, and the
reason is printed at the end of the run.
"""
from __future__ import annotations

import os

import pytest

from pg_cluster import PgCluster, find_binaries

PG_ENV = "DIALOG_AGENT_TEST_PG"
_skipped_because: list[str] = []


@pytest.fixture(scope="session")
def postgres_cluster():
    bin_dir, reason = find_binaries()
    if bin_dir is None:
        _skipped_because.append(reason)
        pytest.skip(f"PostgreSQL tests skipped: {reason}")
    cluster = PgCluster(bin_dir)
    try:
        cluster.start()
        before = os.environ.get(PG_ENV)
        os.environ[PG_ENV] = cluster.new_database("dialog_agent_test")
        yield cluster
    finally:
        cluster.stop()
    if before is None:
        os.environ.pop(PG_ENV, None)
    else:
        os.environ[PG_ENV] = before


@pytest.fixture
def postgres_url(postgres_cluster) -> str:
    """The URL of a new empty database (no tables yet)."""
    return postgres_cluster.new_database()


def pytest_terminal_summary(terminalreporter) -> None:
    if _skipped_because:
        terminalreporter.write_line(f"PostgreSQL tests skipped: {_skipped_because[0]}")
