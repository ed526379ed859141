"""Output files that are never half-written: one path check and one writer for every output.

:func:`check_output_path` checks where a file may go; :func:`output_file` writes it. Used
by :func:`~scurve_ptp.export.write`, :func:`~scurve_ptp.plot.plot_profiles` and
:func:`~scurve_ptp.viz.save_html` (the CLI may use them too). Missing parent folders are
created. The file is written to a temporary file in the target folder (:func:`atomic_file`)
and renamed onto the path when complete. On any failure nothing new is left: the temporary
file is removed and so are the folders this call created. A bad path is an
:class:`~scurve_ptp.InvalidInputError` naming ``path``; a failing disk (full, read-only,
over a size limit) is an :class:`OSError` of the same kind whose message names the file.
An existing device or FIFO (``/dev/null``) cannot be replaced by a rename: it is written
directly.
"""

from __future__ import annotations

import contextlib
import os
import pathlib
import tempfile
from collections.abc import Iterator
from typing import IO, Any

from .errors import InvalidInputError

__all__ = ["atomic_file", "check_output_path", "output_file", "umask"]


def check_output_path(path: Any, argument: str = "path") -> pathlib.Path:
    """``path`` (``~`` expanded, a symbolic link followed) if a file can be put there.

    Args:
        path: A file path (str or ``os.PathLike``).
        argument: The argument's name in the error messages.

    Raises:
        InvalidInputError: (naming ``argument``) not a str or path (the type is named),
            empty, ending in a separator (``"out/dir/"``), ``.`` or ``..``, an existing
            folder, or an ancestor that exists but is not a folder.
    """
    if not isinstance(path, str | os.PathLike):
        raise InvalidInputError(argument, path, "a file path (str or pathlib.Path)",
                                detail=f"got {type(path).__name__}")
    raw = os.fspath(path)
    if not isinstance(raw, str):  # a PathLike of bytes
        raise InvalidInputError(argument, raw, "a file path (str or pathlib.Path)",
                                detail="got bytes")
    if not raw.strip():
        raise InvalidInputError(argument, raw, "a file path (it is empty)")
    if os.path.basename(raw.rstrip()) in ("", ".", ".."):  # "out/dir/": a folder, not a file
        raise InvalidInputError(argument, raw, "a file path, not a folder",
                                detail="it ends in a path separator, '.' or '..'")
    p = pathlib.Path(raw).expanduser()
    if p.is_symlink():
        p = p.resolve()
    if p.is_dir():
        raise InvalidInputError(argument, raw, "a file path, not an existing folder")
    for folder in p.absolute().parents:  # the nearest existing ancestor must be a folder
        if folder.exists():
            if not folder.is_dir():
                raise InvalidInputError(argument, raw, "a path whose parents are folders",
                                        detail=f"{folder} is a file")
            break
    return p


def _disk_error(exc: OSError, path: pathlib.Path, doing: str) -> OSError:
    """An OSError of the same class and errno as ``exc`` naming ``path`` (the file asked
    for, not a temporary one): ``str`` is ``"[Errno 28] No space left on device: 'path'"``,
    ``strerror`` the reason alone (the CLI prints ``--csv: cannot write PATH: reason``)."""
    reason = exc.strerror or str(exc) or type(exc).__name__
    if exc.errno is None:
        return type(exc)(f"cannot {doing} {path}: {reason}")
    # built from (errno, strerror, filename), not set afterwards: str() keeps the reason
    return type(exc)(exc.errno, reason, str(path))


@contextlib.contextmanager
def output_file(path: Any, argument: str = "path") -> Iterator[IO[bytes]]:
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
    p = check_output_path(path, argument)
    created = [f for f in p.absolute().parents if not f.exists()]  # deepest first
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


def umask() -> int:
    """The process umask, read without changing it where Linux shows it (``os.umask``
    alone must set a new value to read the old one, which races with other threads)."""
    with contextlib.suppress(OSError, ValueError):
        for line in pathlib.Path("/proc/self/status").read_text().splitlines():
            if line.startswith("Umask:"):
                return int(line.split()[1], 8)
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_file(path: pathlib.Path) -> Iterator[IO[bytes]]:
    """A binary file handle on a temporary file in ``path``'s folder (which must exist),
    renamed onto ``path`` when the block ends without error, removed otherwise. The file
    gets the usual permissions (``0o666`` less the umask), not the temporary file's
    ``0o600``.

    A ``path`` that exists and is not a regular file (a device such as ``/dev/null``, a
    FIFO) cannot be replaced by a rename: it is opened and written directly.
    """
    if path.exists() and not path.is_file():
        with path.open("wb") as fh:
            yield fh
        return
    fd, tmp = tempfile.mkstemp(dir=path.parent if str(path.parent) else ".",
                               prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            os.fchmod(fh.fileno(), 0o666 & ~umask())
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
