"""`--domain NAME|FILE`: the one option every command that reads a domain shares."""
from __future__ import annotations

from cli.errors import CliError

DOMAIN_HELP = ("the robot's domain: a shipped one ({names}) or a domain file / folder "
               "(docs/domains.md); default: {default}")


def add_domain_option(parser, *, default_help: str | None = None) -> None:
    from dialog_agent.domains import DEFAULT_DOMAIN, shipped_domains

    parser.add_argument("--domain", default=None, metavar="NAME|FILE", help=DOMAIN_HELP.format(
        names=", ".join(shipped_domains()), default=default_help or DEFAULT_DOMAIN))


def load_domain_option(value):
    """The Domain `--domain VALUE` names (None: the default), or a CliError of one line."""
    from dialog_agent.domains import DomainError, load_domain

    try:
        return load_domain(value)
    except DomainError as error:
        raise CliError(f"--domain {error}") from None


def model_label(model: str | None, domain: str | None) -> str:
    """How messages name the model `--model MODEL --domain DOMAIN` runs on: the model as
    given, or (without --model) the model of the named domain."""
    from dialog_agent.paths import model_name

    if model is not None or domain is None:
        return model_name(model)
    return f"the model of the domain {domain}"
