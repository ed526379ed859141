"""Output files that are never half-written: :func:`output_file`.

Used by :func:`~scurve_ptp.viz.save_html` and :func:`~scurve_ptp.plot.plot_profiles`. The
file is written to a temporary file in the target folder (:func:`scurve_ptp.export.atomic_file`)
and renamed onto the path when complete. On any failure nothing new is left: the temporary
file is removed and so are the folders this call created. A bad path is an
:class:`~scurve_ptp.InvalidInputError` naming ``path``; a failing disk (full, read-only,
over a size limit) is an :class:`OSError` of the same kind whose message names the file.
"""

from __future__ import annotations

import contextlib
import os
import pathlib
import stat
from collections.abc import Iterator
from typing import IO

from ..errors import InvalidInputError
from ..export import atomic_file

__all__ = ["check_output_path", "output_file"]


def check_output_path(path: str | os.PathLike[str]) -> pathlib.Path:
    """``path`` (``~`` expanded, a symbolic link followed) if a file can be put there.

    Raises:
        InvalidInputError: (argument ``path``) empty, an existing folder or other non-regular
            file (a device, a pipe), or a parent that exists but is not a folder.
    """
    raw = os.fspath(path)
    if not str(raw).strip():
        raise InvalidInputError("path", str(raw), "a file path (it is empty)")
    p = pathlib.Path(raw).expanduser()
    if p.is_symlink():
        p = p.resolve()
    if p.is_dir():
        raise InvalidInputError("path", str(raw), "a file path, not an existing folder")
    if p.exists() and not stat.S_ISREG(p.stat().st_mode):
        raise InvalidInputError("path", str(raw), "a regular file path (it is a device, "
                                "pipe or socket)")
    for folder in p.parents:  # the nearest existing ancestor must be a folder
        if folder.exists():
            if not folder.is_dir():
                raise InvalidInputError("path", str(raw), "a path whose parents are folders",
                                        detail=f"{folder} is a file")
            break
    return p


def _disk_error(exc: OSError, path: pathlib.Path, doing: str) -> OSError:
    """An OSError of the same class and errno as ``exc`` whose message names ``path``."""
    reason = exc.strerror or str(exc) or type(exc).__name__
    new = type(exc)(f"cannot {doing} {path}: {reason}")
    new.errno = exc.errno
    new.filename = str(path)
    return new


@contextlib.contextmanager
def output_file(path: str | os.PathLike[str]) -> Iterator[IO[bytes]]:
    """A binary handle whose content becomes ``path`` when the block ends without error.

    Missing parent folders are created; on any error (in the block or while writing) the
    temporary file and the folders created here are removed and ``path`` is untouched.
    The file gets the usual permissions (``0o666`` less the umask), not the temporary
    file's ``0o600``.

    Raises:
        InvalidInputError: Bad path (see :func:`check_output_path`), checked first.
        OSError: The folder or the file cannot be written (same class and errno as the
            system's error; the message names the path).
    """
    p = check_output_path(path)
    created = [f for f in (p.parent, *p.parent.parents) if not f.exists()]  # deepest first
    try:
        try:
            p.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise _disk_error(exc, p.parent, "create the folder") from exc
        try:
            with atomic_file(p) as fh:  # the usual permissions (0o666 less the umask)
                yield fh
        except OSError as exc:
            raise _disk_error(exc, p, "write") from exc
    except BaseException:
        for folder in created:  # deepest first
            with contextlib.suppress(OSError):
                folder.rmdir()
        raise
