"""A throwaway PostgreSQL cluster for the tests: initdb in a temp folder, started on a free
port of 127.0.0.1 (its unix socket in that folder too), stopped and deleted at the end.

PostgreSQL refuses to run as root: when the tests run as root the cluster belongs to the
`postgres` system user (the Debian package creates it) and every command runs through
`runuser -u postgres --`. `find_binaries()` says why there is no cluster when PostgreSQL
is not installed, so the tests that need one can be skipped with that reason.
"""
from __future__ import annotations

import glob
import os
import pwd
import shutil
import socket
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

SYSTEM_USER = "postgres"
SEARCH = ("/usr/local/bin", "/usr/lib/postgresql/*/bin")
START_TIMEOUT_S = 60


def _temp_root() -> Path:
    """A new folder the server's user can reach: under /tmp when we are root (a $TMPDIR in
    root's home would be closed to the postgres user)."""
    shared = "/tmp" if os.geteuid() == 0 and os.path.isdir("/tmp") else None
    return Path(tempfile.mkdtemp(prefix="dialog-agent-pg-", dir=shared))


def find_binaries(search: tuple[str, ...] = SEARCH, path: str | None = None
                  ) -> tuple[Path | None, str]:
    """The folder holding initdb and pg_ctl (on `path`, default $PATH, else in `search`),
    or None and the reason there is none."""
    found = shutil.which("initdb", path=path)
    if found and shutil.which("pg_ctl", path=path):
        return Path(found).resolve().parent, ""
    for pattern in search:
        for folder in sorted(glob.glob(pattern), reverse=True):  # the newest version first
            if (Path(folder) / "initdb").exists() and (Path(folder) / "pg_ctl").exists():
                return Path(folder), ""
    return None, ("no PostgreSQL binaries (initdb, pg_ctl) on PATH or in "
                  "/usr/lib/postgresql/*/bin; install the postgresql package")


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@dataclass
class PgCluster:
    """One running cluster; `url(dbname)` is how clients reach a database in it."""

    bin_dir: Path
    root: Path = field(default_factory=_temp_root)
    port: int = field(default_factory=_free_port)
    user: str = SYSTEM_USER
    _databases: int = 0

    @property
    def data_dir(self) -> Path:
        return self.root / "data"

    def _as_owner(self, *command: str) -> list[str]:
        if os.geteuid() != 0:
            return list(command)
        return ["runuser", "-u", SYSTEM_USER, "--", *command]

    def _run(self, *command: str) -> None:
        result = subprocess.run(self._as_owner(*command), capture_output=True, text=True,
                                timeout=START_TIMEOUT_S, cwd=self.root)
        if result.returncode != 0:
            log = self.root / "server.log"
            tail = log.read_text(errors="replace")[-2000:] if log.exists() else ""
            raise RuntimeError(f"{' '.join(command)} failed ({result.returncode}):\n"
                               f"{result.stdout}{result.stderr}{tail}")

    def start(self) -> "PgCluster":
        if os.geteuid() == 0:
            owner = pwd.getpwnam(SYSTEM_USER)  # KeyError: no postgres user to run it as
            os.chown(self.root, owner.pw_uid, owner.pw_gid)
        else:
            self.user = pwd.getpwuid(os.geteuid()).pw_name
        self._run(str(self.bin_dir / "initdb"), "-D", str(self.data_dir), "-U", self.user,
                  "--auth=trust", "-E", "UTF8", "--no-locale", "--no-sync")
        options = (f"-p {self.port} -k {self.root} -c listen_addresses=127.0.0.1 "
                   "-c fsync=off -c synchronous_commit=off -c full_page_writes=off")
        self._run(str(self.bin_dir / "pg_ctl"), "-D", str(self.data_dir), "-w",
                  "-t", str(START_TIMEOUT_S), "-l", str(self.root / "server.log"),
                  "-o", options, "start")
        return self

    def url(self, dbname: str = "postgres") -> str:
        return f"postgresql://{self.user}@127.0.0.1:{self.port}/{dbname}"

    def new_database(self, name: str | None = None) -> str:
        """A fresh, empty database (named `name`, else t_1, t_2, ...); its URL."""
        import psycopg

        self._databases += 1
        name = name or f"t_{self._databases}"
        with psycopg.connect(self.url(), autocommit=True) as db:
            db.execute(f'CREATE DATABASE "{name}"')
        return self.url(name)

    def stop(self) -> None:
        """Stop the server (immediately: nothing in it is kept) and delete its folder."""
        try:
            if (self.data_dir / "postmaster.pid").exists():
                self._run(str(self.bin_dir / "pg_ctl"), "-D", str(self.data_dir),
                          "-m", "immediate", "-w", "stop")
        finally:
            shutil.rmtree(self.root, ignore_errors=True)
