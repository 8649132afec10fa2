"""Writing result files so that a reader never sees half of one.

Every file ``rom`` writes goes through :func:`replacing`: the content is written to a temporary
file of this process's own next to the target (concurrent jobs may share a directory, so no
fixed ``.tmp`` name) and renamed into place only when it is complete.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

__all__ = ["replacing", "write_atomic"]


@contextlib.contextmanager
def replacing(path: Path | str) -> Iterator[Path]:
    """A temporary path to write ``path``'s new content to; renamed onto ``path`` when the block
    ends without error, removed when it raises."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    umask = os.umask(0)
    os.umask(umask)
    os.fchmod(fd, 0o666 & ~umask)  # mkstemp's 0600 is for secrets, not for results
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def write_atomic(path: Path | str, text: str) -> Path:
    """Write ``text`` to ``path`` through :func:`replacing`; return ``path``."""
    with replacing(path) as tmp:
        tmp.write_text(text)
    return Path(path)
