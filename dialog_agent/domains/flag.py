"""`--domain NAME|FILE`: the one option every command that reads a domain shares (the CLI's
commands and the `bench` scripts), with one help text."""
from __future__ import annotations

DOMAIN_HELP = ("the robot's domain: a shipped one ({names}) or a domain file / folder "
               "(docs/domains.md); default: {default}")


def add_domain_option(parser, *, default_help: str | None = None) -> None:
    from dialog_agent.domains import DEFAULT_DOMAIN, shipped_domains

    parser.add_argument("--domain", default=None, metavar="NAME|FILE", help=DOMAIN_HELP.format(
        names=", ".join(shipped_domains()), default=default_help or DEFAULT_DOMAIN))


def domain_of_flag(value, error: type[Exception]):
    """The Domain `--domain VALUE` names (None: the default), or `error` of one line
    ("--domain ...: why") when it cannot be loaded: each front end raises its own kind."""
    from dialog_agent.domains import DomainError, load_domain

    try:
        return load_domain(value)
    except DomainError as problem:
        raise error(f"--domain {problem}") from None
