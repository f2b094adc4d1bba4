"""`--domain NAME|FILE` on the command line: the option (dialog_agent/domains/flag.py), its
one-line error, and how messages name the model it picks."""
from __future__ import annotations

from cli.errors import CliError
from dialog_agent.domains.flag import add_domain_option, domain_of_flag  # noqa: F401  (the commands import add_domain_option from here)


def load_domain_option(value):
    """The Domain `--domain VALUE` names (None: the default), or a CliError of one line."""
    return domain_of_flag(value, CliError)


def model_label(model: str | None, domain: str | None) -> str:
    """How messages name the model `--model MODEL --domain DOMAIN` runs on: the model as
    given, or (without --model) the model of the named domain."""
    from dialog_agent.paths import model_name

    if model is not None or domain is None:
        return model_name(model)
    return f"the model of the domain {domain}"
