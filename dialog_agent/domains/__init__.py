"""Domains: the skills, objects, places and activities of one robot's world (docs/domains.md).

`load_domain("kitchen")`, `load_domain("workbench")` or `load_domain(path)` gives a
`Domain`; everything that knows a kitchen fact today reads it from the kitchen domain."""
from __future__ import annotations

from dialog_agent.domains.loader import (
    DEFAULT_DOMAIN, DomainError, domain_path, domain_reference, load_domain, read_domain,
    shipped_domains,
)
from dialog_agent.domains.model import Activities, Domain, DomainObject, Skill

__all__ = ["Activities", "DEFAULT_DOMAIN", "Domain", "DomainError", "DomainObject", "Skill",
           "domain_path", "domain_reference", "kitchen_domain", "load_domain", "read_domain", "shipped_domains"]


def kitchen_domain() -> Domain:
    """The default domain: the kitchen robot of the paper."""
    return load_domain(DEFAULT_DOMAIN)
