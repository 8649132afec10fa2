"""The environment is the lock file's: every dependency of pyproject.toml is pinned there at a
version its specifier allows, and this environment (which `make test` installs from the lock)
has exactly those versions."""

import tomllib
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import pytest
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def pins(name: str) -> dict[str, str]:
    out = {}
    for line in (ROOT / "requirements" / name).read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            pkg, _, v = line.partition("==")
            assert v, f"requirements/{name}: {line!r} is not an exact pin"
            out[canonicalize_name(pkg)] = v
    return out


@pytest.mark.parametrize(
    "lock,deps",
    [
        ("main.txt", PROJECT["dependencies"]),
        ("dev.txt", PROJECT["dependencies"] + PROJECT["optional-dependencies"]["dev"]),
    ],
)
def test_every_dependency_is_pinned_at_a_version_it_allows(lock, deps):
    pinned = pins(lock)
    for dep in map(Requirement, deps):
        name = canonicalize_name(dep.name)
        assert name in pinned, f"requirements/{lock} lacks {dep.name}: run `make lock`"
        assert dep.specifier.contains(pinned[name], prereleases=True), (
            f"requirements/{lock} pins {dep.name}=={pinned[name]}, outside {dep}: run `make lock`"
        )


def test_the_main_pins_are_the_test_pins():
    main, dev = pins("main.txt"), pins("dev.txt")
    assert {n: dev.get(n) for n in main} == main


def test_this_environment_is_the_lock_files():
    wrong = {}
    for name, pinned in pins("dev.txt").items():
        try:
            have = version(name)
        except PackageNotFoundError:
            have = None
        if have != pinned:
            wrong[name] = (pinned, have)
    assert not wrong, f"installed versions differ from requirements/dev.txt: {wrong} (make test)"
