"""Hypothesis profile for the recognizer's property tests: modest, derandomized, no deadline."""

from hypothesis import HealthCheck, settings

settings.register_profile(
    "recognizer",
    max_examples=80,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
settings.load_profile("recognizer")
