"""The ``rom derive`` contract and its bad-input behaviour."""

import json
import subprocess
import sys

import pytest

from rom.cli import main


def run(*args):
    return subprocess.run([sys.executable, "-m", "rom.cli", *args], capture_output=True, text=True)


def test_derive_json_contract(capsys):
    assert main(["derive", "--motion", "plunge", "--output", "lift", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["motion"] == "plunge" and data["output"] == "lift"
    assert "C_Ls_2" in data["correction"] and data["latex"]


@pytest.mark.parametrize("fmt", ["text", "latex"])
def test_derive_formats(capsys, fmt):
    assert main(["derive", "--motion", "pitch", "--output", "separation", "--format", fmt]) == 0
    assert capsys.readouterr().out.strip()


@pytest.mark.parametrize(
    "args,needle",
    [
        (["derive", "--motion", "heave"], "--motion"),
        (["derive", "--output", "moment"], "--output"),
        (["derive", "--lift-dynamics", "fast"], "--lift-dynamics"),
        (["derive", "--tau-v", "small"], "--tau-v"),
        (["derive", "--order", "0"], "--order"),
        (["derive", "--order", "two"], "--order"),
    ],
)
def test_bad_input_is_one_line_exit_2(args, needle):
    proc = run(*args)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0]
    assert "Traceback" not in proc.stderr
