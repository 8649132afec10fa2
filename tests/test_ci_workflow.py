"""The GitHub Actions workflow (.github/workflows/ci.yml) does what it says: every `run:` step of
every job runs here, in order, in a copy of the project as a fresh clone has it (with this
checkout's environment in place of the job's install), and passes; the plan job's summary is
the plan report."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
import yaml
from project_copy import ROOT, environment, project_copy

WORKFLOW = ROOT / ".github/workflows/ci.yml"
JOBS = yaml.safe_load(WORKFLOW.read_text())["jobs"]
# the actions the jobs use: GitHub's own checkout, Python and artifact steps only
ACTIONS = {"actions/checkout@v4", "actions/setup-python@v5", "actions/upload-artifact@v4"}


def test_the_workflow_uses_only_the_known_actions_and_each_job_installs_first():
    for name, job in JOBS.items():
        uses = [s["uses"] for s in job["steps"] if "uses" in s]
        assert set(uses) <= ACTIONS, (name, uses)
        runs = [s["run"] for s in job["steps"] if "run" in s]
        assert runs and runs[0] == "make install-dev", name  # the README's test setup
    assert JOBS["run-workflow"]["needs"] == ["linting", "formatting"]


@pytest.fixture(scope="module")
def project(tmp_path_factory):
    # the .test run's warm derivation cache: this test is about the steps, not deriving again
    return project_copy(
        tmp_path_factory.mktemp("ci") / "project", caches=(".test/results/derived/cache",)
    )


@pytest.mark.parametrize("job", sorted(JOBS))
def test_every_run_step_of_the_job_passes(job, project, tmp_path):
    summary = tmp_path / "summary.md"
    env = {**environment(project), "GITHUB_STEP_SUMMARY": str(summary), "CI": "true"}
    for step in JOBS[job]["steps"]:
        if "run" not in step:
            continue
        proc = subprocess.run(
            step["run"], shell=True, cwd=project, env=env, capture_output=True, text=True
        )
        assert proc.returncode == 0, (step.get("name"), proc.stdout[-2000:], proc.stderr[-2000:])
    if job == "plan":
        text = summary.read_text()
        assert text == (project / "results/plan/plan.md").read_text()
        assert "CPU" in text and "would run" in text.lower(), text[:500]


def test_the_artifact_is_the_plan_directory():
    upload = next(s for s in JOBS["plan"]["steps"] if s.get("uses", "").startswith("actions/up"))
    assert upload["with"]["path"] == "results/plan/"
    assert Path(ROOT / "workflow/plan_report.py").is_file()
