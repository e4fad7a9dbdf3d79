"""Hypothesis profiles for the recognizer's property tests.

``recognizer`` (default): modest, derandomized, no deadline — stable in CI.
``recognizer-long``: many random examples, for a bug hunt
(``HYPOTHESIS_PROFILE=recognizer-long pytest tests/recognizer``).
Neither writes an example database (tests write nothing into the checkout).
"""

import os

from hypothesis import HealthCheck, settings

_quiet = [HealthCheck.too_slow, HealthCheck.data_too_large]
settings.register_profile(
    "recognizer",
    max_examples=80,
    deadline=None,
    derandomize=True,
    suppress_health_check=_quiet,
    database=None,
)
settings.register_profile(
    "recognizer-long",
    max_examples=2000,
    deadline=None,
    suppress_health_check=_quiet,
    database=None,
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "recognizer"))
