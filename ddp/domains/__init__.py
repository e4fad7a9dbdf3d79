"""Domain packages: what makes the generic core an office robot (or anything else).

Each subpackage exports ``DOMAIN``, a :class:`ddp.executive.domain.Domain`; a scenario
names the package with ``[scenario] domain = "ddp.domains.office"`` (the default).
"""
