"""Shared fixtures: an isolated derivation cache per test session."""

import pytest


@pytest.fixture(autouse=True, scope="session")
def _isolated_cache(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("ROM_CACHE_DIR", str(tmp_path_factory.mktemp("rom-cache")))
    yield
    mp.undo()
