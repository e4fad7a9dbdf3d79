"""The behavior system and the closed loop, knowing no domain.

The DD engine: behaviors (``behavior``) with their activation dynamics (``activation``),
sensor filters (``filters``), the engine (``engine``) and the mixer (``mixer``), influence
matrices (``influence``) and team variables (``team``); none of these imports the
simulator. The closed loop (``loop``) with recording (``recorder``), events
(``events``) and online recognition (``recognition_hook``). The office's behaviors and
percepts are in ``ddp.domains.office``; plan-as-advice execution in ``ddp.executive``.
"""
