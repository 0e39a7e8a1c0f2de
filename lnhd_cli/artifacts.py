"""Reading inputs and writing outputs: one place for both.

Inputs: :func:`read_text` reads a file or standard input (``-``) as UTF-8 (a
byte-order mark is dropped), refusing bytes that are not UTF-8 and control
characters with their line and column.

Outputs: :func:`check_outputs` classifies every output a command will write
before any work starts, and :func:`atomic_write` writes one by its kind:

- ``-`` (and ``/dev/stdout``): standard output; ``/dev/stderr``: standard error; ``/dev/fd/N``:
  that descriptor (never reopened, which would truncate what the shell redirected);
- a regular file, or a name that does not exist yet: a temporary file beside
  it, then a rename over it, so it is never half-written; the new file gets the
  mode the umask gives (0666 minus the umask), like a file the shell creates;
- a symbolic link: written through to the file it points to (the link stays);
- a FIFO or a character device (``/dev/null``, a terminal): written in place,
  never renamed over;
- a folder, an empty name, a name ending in ``/``, a path under a regular file
  or in a folder that cannot be written: an :class:`InputError` naming the option.

Missing parent folders are created when the first output is written, never
while checking, so a command that stops on bad input leaves nothing behind.
The run manifest is docs/formats.md, "Artifacts".
"""

from __future__ import annotations

import hashlib
import json
import os
import platform
import re
import stat
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

from lnhd_cli.errors import InputError, WorkError, encodable, shown_name

_CONTROL = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]")
_FD_PATH = re.compile(r"^/(?:dev/fd|proc/self/fd)/(\d+)$")


def _line_column(text: str, index: int) -> tuple[int, int]:
    line = text.count("\n", 0, index) + 1
    return line, index - (text.rfind("\n", 0, index) + 1) + 1


def decode_text(raw: bytes, name: str) -> str:
    """UTF-8 bytes -> text without a byte-order mark; bad bytes and control characters located."""
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line, column = _line_column(raw[:exc.start].decode("utf-8", "replace"), exc.start)
        raise InputError(f"not UTF-8 text: byte 0x{raw[exc.start]:02x} cannot be decoded",
                         file=name, line=line, column=column) from None
    if text.startswith("\ufeff"):
        text = text[1:]
    bad = _CONTROL.search(text)
    if bad:
        line, column = _line_column(text, bad.start())
        raise InputError(f"control character 0x{ord(bad.group()):02x} is not allowed in text",
                         file=name, line=line, column=column)
    return text


MAX_INPUT_BYTES = 256 * 1024 * 1024  # the largest input read (a log of millions of rows fits)


def read_text(path: str, limit: int = MAX_INPUT_BYTES) -> tuple[str, str]:
    """Text of ``path`` (``-`` is standard input) and the name to use in messages.

    At most ``limit`` bytes: one more is read to tell, never the whole of an endless
    source (``/dev/zero``, ``yes |``), and more is an :class:`InputError`.
    """
    if path == "-":
        if sys.stdin is None:  # the shell closed it (<&-)
            raise InputError("standard input is closed: nothing to read", file="<stdin>")
        stream = getattr(sys.stdin, "buffer", None)
        raw = stream.read(limit + 1) if stream is not None else sys.stdin.read(limit + 1).encode("utf-8")
        return decode_text(_within(raw, limit, "<stdin>"), "<stdin>"), "<stdin>"
    if not path:
        raise InputError("an input file name is empty")
    name = shown_name(path)
    if _fd_alias(path) in (1, 2):  # reading one's own stdout (a pipe) would wait forever
        raise InputError(f"{name} is an output, not an input", file=path)
    try:
        with open(path, "rb") as handle:
            raw = handle.read(limit + 1)
    except FileNotFoundError:
        raise InputError(f"no such file: {name}", file=path) from None
    except IsADirectoryError:
        raise InputError(f"is a directory, not a file: {name}", file=path) from None
    except NotADirectoryError:
        raise InputError(f"no such file (a parent is not a folder): {name}", file=path) from None
    except PermissionError:
        raise InputError(f"permission denied: {name}", file=path) from None
    except OSError as exc:  # a socket, a device that cannot be read, ...
        raise InputError(f"cannot read {name}: {exc.strerror or exc}", file=path) from None
    return decode_text(_within(raw, limit, path), path), path


def _within(raw: bytes, limit: int, name: str) -> bytes:
    if len(raw) > limit:
        raise InputError(f"larger than {_megabytes(limit)}: not a file lnhd reads", file=name)
    return raw


def _megabytes(limit: int) -> str:
    mb = 1024 * 1024
    return f"{limit // mb} MB" if limit % mb == 0 else f"{limit} bytes"


# ----------------------------------------------------------------------------- outputs
STDOUT, STDERR, FILE, STREAM, FD = "stdout", "stderr", "file", "stream", "fd"


def _fd_alias(path: str) -> int | None:
    """The descriptor a /dev/stdout-like name stands for (opening it anew would truncate)."""
    if path == "/dev/stdout":
        return 1
    if path == "/dev/stderr":
        return 2
    match = _FD_PATH.match(path)
    return int(match.group(1)) if match else None


def classify_output(path: str | os.PathLike, option: str = "output") -> tuple[str, str | None]:
    """(kind, resolved path) of an output target, or an :class:`InputError` naming ``option``.

    Kinds: ``stdout``; ``fd`` (a /dev/fd/N name: written to that descriptor); ``stream``
    (FIFO or character device, written in place); ``file`` (written atomically).
    """
    text = os.fspath(path)
    shown = shown_name(text) if text else text
    fd = 1 if isinstance(path, str) and path == "-" else _fd_alias(text)
    if fd in (1, 2):
        if (sys.stdout if fd == 1 else sys.stderr) is None:  # the shell closed it (>&-)
            raise InputError(f"{option} {shown}: standard {'output' if fd == 1 else 'error'} "
                             "is closed")
        return (STDOUT if fd == 1 else STDERR), None
    if not text:
        raise InputError(f"{option}: the file name is empty")
    if fd is not None:
        _check_descriptor(fd, option, shown)
        return FD, str(fd)
    if text.endswith("/") or os.path.basename(text) in (".", ".."):
        raise InputError(f"{option} {shown}: names a folder, not a file")
    real = os.path.realpath(text)  # symbolic links: write through to their target
    try:
        info = os.stat(real)
    except FileNotFoundError:
        info = None
    except NotADirectoryError:
        info = None  # the parent walk below says which part is not a folder
    except OSError as exc:
        raise InputError(f"{option} {shown}: cannot use it ({exc.strerror})") from None
    if info is not None:
        if stat.S_ISDIR(info.st_mode):
            raise InputError(f"{option} {shown}: is a folder, not a file")
        if stat.S_ISFIFO(info.st_mode) or stat.S_ISCHR(info.st_mode):
            if not os.access(real, os.W_OK):
                raise InputError(f"{option} {shown}: permission denied")
            return STREAM, real
        if not stat.S_ISREG(info.st_mode):
            raise InputError(f"{option} {shown}: is not a regular file, FIFO or character device")
    _check_filesystem(real, shown, option)
    _check_parent(real if os.path.islink(text) else text, shown, option)
    return FILE, real


def _check_descriptor(fd: int, option: str, shown: str) -> None:
    """A /dev/fd/N output: N must be open for writing (the shell's ``3>file``)."""
    import fcntl

    try:
        flags = fcntl.fcntl(fd, fcntl.F_GETFL)
    except OSError:
        raise InputError(f"{option} {shown}: descriptor {fd} is not open") from None
    if flags & os.O_ACCMODE == os.O_RDONLY:
        raise InputError(f"{option} {shown}: descriptor {fd} is open for reading only")


# the kernel's own filesystems: their files are interfaces, a new file cannot be made there
_PSEUDO_FILESYSTEMS = {"proc", "sysfs", "cgroup", "cgroup2", "debugfs", "tracefs", "securityfs",
                       "configfs", "pstore", "bpf", "efivarfs", "fusectl", "binfmt_misc", "devpts",
                       "mqueue", "nsfs", "rpc_pipefs", "autofs"}


def _check_filesystem(real: str, shown: str, option: str) -> None:
    """Refuse a file on /proc, /sys and the like (a write there fails, or does something else)."""
    mount, kind = _mount_of(real)
    if kind in _PSEUDO_FILESYSTEMS:
        raise InputError(f"{option} {shown}: {mount} is the kernel's {kind} filesystem, "
                         "not a place for files")


def _mount_of(real: str) -> tuple[str | None, str | None]:
    """The mount point holding the absolute path ``real`` and its filesystem type (Linux's
    /proc/self/mountinfo; (None, None) where there is none)."""
    try:
        with open("/proc/self/mountinfo", encoding="utf-8", errors="replace") as handle:
            lines = handle.read().splitlines()
    except OSError:
        return None, None
    best, kind = None, None
    for line in lines:
        fields = line.split(" ")
        if "-" not in fields or len(fields) < 5:
            continue
        mount = re.sub(r"\\([0-7]{3})", lambda m: chr(int(m.group(1), 8)), fields[4])
        inside = real == mount or real.startswith(mount.rstrip("/") + "/")
        if inside and (best is None or len(mount) >= len(best)):  # later mounts hide earlier ones
            best, kind = mount, fields[fields.index("-") + 1]
    return best, kind


def _check_parent(where: str, text: str, option: str) -> None:
    """The nearest existing ancestor of ``where`` must be a folder we may create files in."""
    parent = os.path.dirname(where) or "."
    while not os.path.lexists(parent):
        up = os.path.dirname(parent) or "."
        if up == parent:
            break
        parent = up
    if not os.path.isdir(parent):
        raise InputError(f"{option} {text}: {shown_name(parent)} is not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"{option} {text}: cannot create files in {shown_name(parent)} "
                         "(permission denied)")


def check_outputs(files: dict[str, str | None] | None = None, *, folder: str | None = None,
                  folder_option: str = "--out", folder_files: tuple[str, ...] | list[str] = (),
                  folder_dirs: tuple[str, ...] | list[str] = (), stdout: bool = False) -> Path | None:
    """Check every output of a command before any work starts; returns the folder's path.

    ``files`` maps an option to its target (None: not asked for); ``folder`` is an
    ``--out`` folder whose files ``folder_files`` (and subfolders ``folder_dirs``) the
    command writes; ``stdout``: the command writes its result to standard output.
    Refuses a target that cannot be written, two outputs on one file, and two outputs
    on standard output. Creates nothing.
    """
    seen: dict[str, str] = {}
    stdout_by = None
    if stdout and sys.stdout is None:
        raise InputError("standard output is closed: the result goes there")

    def claim(kind: str, where: str | None, option: str, target: str) -> None:
        nonlocal stdout_by
        shown = shown_name(target)
        if kind == STDOUT:
            if stdout_by is not None:
                raise InputError(f"{option} {shown}: standard output already carries {stdout_by}")
            stdout_by = option
        elif kind == FILE:
            if where in seen:
                raise InputError(f"{option} {shown}: the same file as {seen[where]}")
            seen[where] = option

    out_dir = None
    if folder is not None:
        out_dir = check_out_dir(folder, folder_option)
        for name in folder_dirs:
            check_out_dir(str(out_dir / name), folder_option)
        for name in folder_files:
            kind, where = classify_output(out_dir / name, folder_option)
            claim(kind, where, folder_option, str(out_dir / name))
    for option, target in (files or {}).items():
        if target is None:
            continue
        kind, where = classify_output(target, option)
        claim(kind, where, option, target)
    return out_dir


def check_out_dir(out: str, option: str = "--out") -> Path:
    """An output folder: it exists as a folder, or can be created. Creates nothing."""
    if out == "-":
        raise InputError(f"{option} needs a folder, not '-'")
    if not out:
        raise InputError(f"{option}: the folder name is empty")
    real, shown = os.path.realpath(out), shown_name(out)
    _check_filesystem(real, shown, option)
    if os.path.exists(real):
        if not os.path.isdir(real):
            raise InputError(f"{option} {shown}: exists and is not a folder")
        if not os.access(real, os.W_OK | os.X_OK):
            raise InputError(f"{option} {shown}: cannot create files in it (permission denied)")
    else:
        _check_parent(real if os.path.islink(out) else out.rstrip("/") or "/", shown, option)
    return Path(out)


def _umask_mode() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


_RECORDINGS: list[list[Path]] = []


@contextmanager
def recording_writes():
    """Yields a list that collects the (resolved) path of every file :func:`atomic_write`
    writes in this process inside the block: what a run wrote, for its manifest."""
    written: list[Path] = []
    _RECORDINGS.append(written)
    try:
        yield written
    finally:
        _RECORDINGS.remove(written)


def atomic_write(path: str | Path, data: str | bytes) -> None:
    """Write one output by its kind (see the module docstring): atomically for files.

    A write the system refuses (a full disk, /dev/full) is a :class:`WorkError` naming the path.
    """
    # a file name that is not UTF-8 and was not shown_name()d is written as \xNN, not refused
    raw = encodable(data).encode("utf-8") if isinstance(data, str) else data
    kind, where = classify_output(path)
    try:
        _write(kind, where, raw)
        for written in _RECORDINGS:
            if kind == FILE:
                written.append(Path(where))
    except BrokenPipeError:
        raise
    except OSError as exc:
        shown = {STDOUT: "standard output", STDERR: "standard error"}.get(kind) or shown_name(
            os.fspath(path))
        raise WorkError(f"cannot write {shown}: {exc.strerror or exc}") from None


def _write(kind: str, where: str | None, raw: bytes) -> None:
    if kind == STDOUT:
        sys.stdout.flush()
        stream = getattr(sys.stdout, "buffer", None)
        if stream is None:
            sys.stdout.write(raw.decode("utf-8"))
        else:
            stream.write(raw)
        sys.stdout.flush()
        return
    if kind == STDERR:
        sys.stderr.write(raw.decode("utf-8"))
        sys.stderr.flush()
        return
    if kind == FD:
        _write_all(int(where), raw)
        return
    if kind == STREAM:
        with open(where, "wb") as handle:
            handle.write(raw)
        return
    target = Path(where)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        os.fchmod(fd, _umask_mode())  # mkstemp makes 0600
        with os.fdopen(fd, "wb") as handle:
            handle.write(raw)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _write_all(fd: int, raw: bytes) -> None:
    view = memoryview(raw)
    while view:
        view = view[os.write(fd, view):]


def sha256_file(path: str | Path) -> str:
    """The SHA-256 of a file's bytes, as hex (read in 1 MiB blocks)."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def package_versions() -> dict[str, str]:
    """Python's version and those of lnhd and its main dependencies that are installed."""
    from importlib import metadata

    versions = {"python": platform.python_version()}
    for name in ("lnhd", "numpy", "scipy", "pydantic", "pyyaml", "typer", "pybullet",
                 "gymnasium", "matplotlib", "rich"):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            pass
    return versions


def write_json(path: str | Path, data) -> None:
    """Indented JSON with sorted keys, atomically; NaN and infinities are refused."""
    atomic_write(path, json.dumps(data, indent=2, sort_keys=True, allow_nan=False) + "\n")


def write_manifest(out_dir: str | Path, *, command: list[str], inputs: dict[str, str],
                   outputs: list[str], seed: int | None, walk_seed: int | None = None,
                   perturbation: int | None = None) -> None:
    """manifest.json: command line, versions, seed, SHA-256 of inputs and outputs; with
    ``walk_seed``, the seed of the walks' sensor noise (``lnhd train``'s scenario seed); with
    ``perturbation``, which perturbed start the walk had (``lnhd simulate --perturb``).

    ``inputs`` maps a role to a file path; ``outputs`` are names inside ``out_dir``.
    """
    out_dir = Path(out_dir)
    hashed_inputs = {role: {"path": str(path), "sha256": sha256_file(path)}
                     for role, path in inputs.items()}
    manifest = {
        "command": command,
        "versions": package_versions(),
        "seed": seed,
        "inputs": hashed_inputs,
        "outputs": {name: sha256_file(out_dir / name) for name in sorted(outputs)},
    }
    if walk_seed is not None:
        manifest["walk_seed"] = walk_seed
    if perturbation is not None:
        manifest["perturbation"] = perturbation
    write_json(out_dir / "manifest.json", manifest)

