"""The office domain: a mail-delivery robot in corridors with doors and rooms.

Files follow the data flow: ``percepts`` (sensor filters: walls, doors, corridor, no
progress) → ``behaviors`` (the paper's Table 1) → ``mcl`` (Monte Carlo localization on
the laser) → ``localization`` and ``corridor`` (``At(door)``, ``InCorridor``,
``InRoom(room)`` from the pose estimate) → ``problems`` and ``errand`` (PDDL problems for
``domains/pddl/office/domain.pddl``, from a floor plan and the letters) and ``faults``
(closed doors, drift, timed goals); ``floors`` generates floor plans. ``DOMAIN`` puts
them together for scenarios.
"""

from ddp.domains.office.domain import DOMAIN

__all__ = ["DOMAIN"]
