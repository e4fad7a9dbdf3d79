"""The behavior system and the closed loop.

Behaviors (``behavior``) with their activation dynamics (``activation``), sensor filters
(``filters``, ``office_percepts``), the DD engine (``engine``) and mixer (``mixer``); the
closed loop (``loop``) with recording (``recorder``) and online recognition
(``recognition_hook``); influence matrices (``influence``) and team variables (``team``);
plan-as-advice execution and deliberation (``executor``, ``deliberation``, ``operators``,
``faults``). Example 1's behaviors are in ``office_behaviors``.
"""
