"""Test configuration: hypothesis runs derandomized in CI, so a CI run is reproducible."""

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, print_blob=True)
settings.register_profile("dev", print_blob=True)
settings.load_profile("ci" if os.environ.get("CI") else "dev")


def pytest_collection_modifyitems(config, items):
    """The soak tests first: run in parallel (``-n``, each file in one process), the longest file
    then starts at once beside the others instead of last."""
    items.sort(key=lambda item: item.get_closest_marker("soak") is None)
