"""Many Snakemake dry runs from one process that has imported Snakemake once.

``python tests/dry_runs.py WORKERS CONFIG...`` runs ``snakemake -n --nolock --cores 1
--configfiles CONFIG`` for each config in the current directory, each run in a fresh fork of
this process, at most ``WORKERS`` at a time. A fork shares nothing with the other runs (each
parses the Snakefile and imports the project's code itself); it only skips the second or so of
importing Snakemake and its plugins that a new interpreter spends before the workflow is even
read, about half of a dry run's CPU (tests/dag_probe.py runs about fifty of them).

Each run's standard output and error go to ``CONFIG.out`` and ``CONFIG.err``; the last line
printed here is a JSON object, config -> exit status.
"""

from __future__ import annotations

import json
import os
import sys


def _preload() -> None:
    # what every `snakemake -n` imports before it reads the Snakefile
    import snakemake.api  # noqa: F401
    import snakemake.cli  # noqa: F401
    import snakemake.dag  # noqa: F401
    import snakemake.executors.local  # noqa: F401
    import snakemake.scheduling.job_scheduler  # noqa: F401
    import snakemake.workflow  # noqa: F401


def _child(config: str) -> None:
    """In the fork: one dry run of ``config``, its output to files; never returns."""
    status = 1
    try:
        for fd, suffix in ((1, ".out"), (2, ".err")):
            out = os.open(config + suffix, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(out, fd)
            os.close(out)
        sys.argv = ["snakemake", "-n", "--nolock", "--cores", "1", "--configfiles", config]
        import snakemake.cli

        try:
            snakemake.cli.main()
            status = 0
        except SystemExit as exit_:
            status = exit_.code if isinstance(exit_.code, int) else 1
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)


def dry_runs(configs: list[str], workers: int) -> dict[str, int]:
    """Config -> exit status of its dry run, ``workers`` forks at a time."""
    _preload()
    running: dict[int, str] = {}
    status: dict[str, int] = {}
    pending = list(configs)
    while pending or running:
        while pending and len(running) < workers:
            config = pending.pop(0)
            pid = os.fork()
            if pid == 0:
                _child(config)
            running[pid] = config
        pid, wait_status = os.wait()
        status[running.pop(pid)] = os.waitstatus_to_exitcode(wait_status)
    return status


if __name__ == "__main__":
    workers, *configs = sys.argv[1:]
    print(json.dumps(dry_runs(configs, int(workers))))
