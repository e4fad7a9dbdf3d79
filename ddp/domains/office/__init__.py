"""The office domain: a mail-delivery robot in corridors with doors and rooms.

Files follow the data flow: ``percepts`` (sensor filters: walls, doors, corridor) →
``behaviors`` (the paper's Table 1) → ``localization`` and ``corridor`` (``At(door)``,
``InCorridor`` from the pose estimate) → ``problems`` (PDDL problems for
``domains/pddl/office/domain.pddl``) and ``faults`` (closed doors, drift, timed goals).
``DOMAIN`` puts them together for scenarios.
"""

from ddp.domains.office.domain import DOMAIN

__all__ = ["DOMAIN"]
