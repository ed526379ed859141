"""The command line's output files: the sample formats (one ``--<name>`` flag per entry of
:data:`scurve_ptp.export.FORMATS`, generated), ``--plot`` and ``--html``; their paths are
checked before planning and written all or nothing (:class:`Outputs`).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import pathlib
import tempfile
from typing import Any

from ..errors import InvalidInputError
from .common import CliError

__all__ = ["OUTPUT_FLAGS", "SAMPLE_FLAGS", "Outputs", "add_output_options", "check_outputs",
           "output_path", "plot_path", "write_outputs"]

#: Flag names of the export formats whose flag is not their file-name ending.
_FLAG_NAMES = {".ros2.json": "ros-json", ".yaml": "ros-yaml"}


def _sample_flags() -> dict[str, tuple[str, str]]:
    """``--flag`` -> (format key of FORMATS, help) for every export format (one flag per
    writer: ``.yml`` is ``.yaml``'s)."""
    from ..export import FORMATS

    flags: dict[str, tuple[str, str]] = {}
    seen: set[Any] = set()
    for key, writer in FORMATS.items():
        if writer in seen:
            continue
        seen.add(writer)
        doc = (writer.__doc__ or "").strip().split("\n")[0].rstrip(".")
        flag = "--" + _FLAG_NAMES.get(key, key.lstrip(".").replace(".", "-"))
        flags[flag] = (key, f"write the samples (one per --dt) as {key}: {doc}")
    return flags


SAMPLE_FLAGS = _sample_flags()
"""The sample-output flags, ``--csv`` … (``--ros-yaml``: ROS 2 YAML), from export.FORMATS."""
OUTPUT_FLAGS = (*SAMPLE_FLAGS, "--plot", "--html")


def add_output_options(p: argparse.ArgumentParser) -> None:
    """The output flags: one per export format, ``--plot``, ``--html``."""
    for flag, (_, text) in SAMPLE_FLAGS.items():
        p.add_argument(flag, metavar="FILE", help=text.replace("%", "%%"))
    p.add_argument("--plot", metavar="FILE", help="write the profile plot; the extension "
                   "picks the format: .png, .pdf, .svg, .jpg")
    p.add_argument("--html", metavar="FILE", help="write the offline Meshcat page")


def output_path(flag: str, value: str | os.PathLike[str]) -> pathlib.Path:
    """Check before planning that an output file can be written; nothing is left behind.

    The nearest existing ancestor must be a folder in which the missing folders and a file
    can be created: a probe creates them and removes them again (they are created for good
    when the outputs are written, and removed if writing fails). A symlink is followed: the
    file it points to is the one written.

    Raises:
        CliError: The path is an existing folder, an ancestor is a file, a symlink loop, or
            the folder or file cannot be created.
    """
    path = pathlib.Path(value).expanduser()
    if path.is_dir():
        raise CliError(f"{flag}: {path} is a folder; give a file path")
    for folder in path.absolute().parents:  # the nearest existing ancestor must be a folder
        if folder.exists():
            if not folder.is_dir():
                raise CliError(f"{flag}: cannot write {path}: {folder} is a file, not a folder")
            break
    if path.is_symlink():
        existed = path.exists()
        try:
            with path.open("ab"):  # follows the link; a loop fails here
                pass
        except OSError as exc:
            raise CliError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None
        if not existed:
            with contextlib.suppress(OSError):
                pathlib.Path(os.path.realpath(path)).unlink()
        path = pathlib.Path(os.path.realpath(path))
    _probe(flag, path)
    return path


def _probe(flag: str, path: pathlib.Path) -> None:
    """Create the missing folders of ``path`` and a temporary file beside it, then remove
    them again: a folder that cannot be created or written fails here, before planning."""
    created: list[pathlib.Path] = []
    try:
        for folder in reversed([f for f in path.absolute().parents if not f.exists()]):
            folder.mkdir()
            created.append(folder)
        if path.exists() and not path.is_file():
            return  # a device or FIFO is written directly
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".probe")
        os.close(fd)
        os.unlink(tmp)
        if path.exists() and not os.access(path, os.W_OK):
            raise PermissionError(13, "Permission denied")
    except OSError as exc:
        raise CliError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None
    finally:
        for folder in reversed(created):
            with contextlib.suppress(OSError):
                folder.rmdir()


class Outputs:
    """All-or-nothing output files: :meth:`temp` gives a temporary path beside each target
    (its folders created and remembered); :meth:`commit` renames them all onto their
    targets; :meth:`abort` removes the temporary files and the folders it created."""

    def __init__(self) -> None:
        self.pending: list[tuple[str, pathlib.Path, pathlib.Path]] = []
        self.created: list[pathlib.Path] = []

    def temp(self, flag: str, path: pathlib.Path) -> pathlib.Path:
        if path.exists() and not path.is_file():  # /dev/null, a FIFO: written directly
            return path
        missing = [f for f in path.absolute().parents if not f.exists()]
        try:
            for folder in reversed(missing):
                folder.mkdir()
                self.created.append(folder)
            fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.",
                                       suffix=f".tmp{path.suffix}")
            os.close(fd)
        except OSError as exc:
            raise CliError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None
        self.pending.append((flag, path, pathlib.Path(tmp)))
        return pathlib.Path(tmp)

    def commit(self) -> list[pathlib.Path]:
        for flag, path, tmp in self.pending:
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise CliError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None
        done = [path for _, path, _ in self.pending]
        self.pending, self.created = [], []
        return done

    def abort(self) -> None:
        for _, _, tmp in self.pending:
            with contextlib.suppress(OSError):
                tmp.unlink()
        for folder in reversed(self.created):
            with contextlib.suppress(OSError):
                folder.rmdir()
        self.pending, self.created = [], []

    def write(self, flag: str, path: pathlib.Path, fn: Any) -> None:
        """``fn(tmp_path)`` writes the output; an OSError names the option and the path."""
        tmp = self.temp(flag, path)
        try:
            fn(tmp)
        except OSError as exc:
            if exc.filename is not None and str(exc.filename) == str(tmp):
                exc.filename = str(path)
            raise CliError(f"{flag}: cannot write {path}: {exc.strerror or exc}") from None


def _dest(flag: str) -> str:
    """The argparse attribute of an option: ``--ros-yaml`` -> ``ros_yaml``."""
    return flag[2:].replace("-", "_")


def _distinct_outputs(values: dict[str, str | os.PathLike[str] | None]) -> None:
    """Reject two output options that name the same file (the later would overwrite it).

    Paths are compared after ``~`` expansion and ``os.path.realpath`` (``a/../o.csv`` and a
    symlink to the same file are the same path); two existing files are also compared with
    ``os.path.samefile`` (hard links).

    Raises:
        CliError: Two options name the same file.
    """
    seen: list[tuple[str, pathlib.Path, str]] = []
    for flag, value in values.items():
        if not value:
            continue
        path = pathlib.Path(value).expanduser()
        real = os.path.realpath(path)  # never raises (a symlink loop is left to _output_path)
        for other, prev, prev_real in seen:
            same = real == prev_real
            if not same:
                with contextlib.suppress(OSError, ValueError):
                    same = path.is_file() and prev.is_file() and os.path.samefile(path, prev)
            if same:
                raise CliError(f"{flag}: {path} is also the {other} output; give each "
                               "output its own file")
        seen.append((flag, path, real))


def plot_path(flag: str, value: str | os.PathLike[str]) -> pathlib.Path:
    from ..errors import InvalidInputError
    from ..plot import figure_path

    try:
        figure_path(value)
    except InvalidInputError as exc:
        raise CliError(f"{flag}: {exc}") from None
    return output_path(flag, value)


def _write_samples(plan: Any, dt: float, paths: dict[str, pathlib.Path],
                   outs: Outputs) -> None:
    """Write the plan's samples (made once) to each path, in the format of its flag
    (``--csv`` → ``.csv``, ``--ros-yaml`` → ROS 2 YAML), through ``outs`` (temporary files,
    renamed at the end)."""
    from ..export import write

    if not paths:
        return
    samples = plan.sample(dt)
    for flag, path in paths.items():
        outs.write(flag, path, lambda tmp, f=flag: write(plan, tmp, dt=dt,
                                                         fmt=SAMPLE_FLAGS[f][0],
                                                         samples=samples))




def check_outputs(args: argparse.Namespace) -> dict[str, pathlib.Path]:
    """Every output path of ``args`` checked (and distinct) before any planning or printing:
    flag -> path."""
    _distinct_outputs({flag: getattr(args, _dest(flag)) for flag in OUTPUT_FLAGS})
    outputs = {flag: output_path(flag, getattr(args, _dest(flag)))
               for flag in (*SAMPLE_FLAGS, "--html") if getattr(args, _dest(flag))}
    if "--html" in outputs:  # before planning: the page is written through a temporary name
        from ..viz.page import check_html_name

        try:
            check_html_name(outputs["--html"], args.html)
        except InvalidInputError as exc:
            raise CliError(f"--html: {exc}") from None
    if args.plot:
        outputs["--plot"] = plot_path("--plot", args.plot)
    return outputs


def write_outputs(plan: Any, dt: float, outputs: dict[str, pathlib.Path], title: str
                  ) -> list[pathlib.Path]:
    """Write the plan's samples, plot and page to ``outputs`` (all or nothing)."""
    outs = Outputs()
    try:
        _write_samples(plan, dt, {f: outputs[f] for f in SAMPLE_FLAGS if f in outputs}, outs)
        if "--plot" in outputs:
            from ..plot import plot_profiles

            outs.write("--plot", outputs["--plot"],
                       lambda tmp: plot_profiles(plan, tmp, title=title))
        if "--html" in outputs:
            from ..viz.page import save_html

            outs.write("--html", outputs["--html"], lambda tmp: save_html(plan, tmp))
        return outs.commit()
    except BaseException:
        outs.abort()
        raise
