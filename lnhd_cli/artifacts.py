"""Writing outputs: atomic files, ``-`` for stdout, and the run manifest (FORMAT.md section 6)."""

from __future__ import annotations

import hashlib
import json
import os
import platform
import sys
import tempfile
from pathlib import Path

from lnhd_cli.errors import InputError


def read_text(path: str) -> tuple[str, str]:
    """Text of ``path`` (``-`` is standard input) and the name to use in messages."""
    if path == "-":
        return sys.stdin.read(), "<stdin>"
    try:
        return Path(path).read_text(encoding="utf-8"), path
    except FileNotFoundError:
        raise InputError(f"no such file: {path}", file=path) from None
    except IsADirectoryError:
        raise InputError(f"is a directory, not a file: {path}", file=path) from None
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text ({exc.reason})", file=path) from None


def atomic_write(path: str | Path, data: str | bytes) -> None:
    """Write to a temporary file beside ``path``, then rename over it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(raw)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_output(target: str, text: str) -> None:
    """``-`` writes to standard output, anything else atomically to that file."""
    if target == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
    else:
        atomic_write(target, text)


def sha256_file(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def sha256_text(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def package_versions() -> dict[str, str]:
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
    atomic_write(path, json.dumps(data, indent=2, sort_keys=True, allow_nan=False) + "\n")


def write_manifest(out_dir: str | Path, *, command: list[str], inputs: dict[str, str],
                   outputs: list[str], seed: int | None) -> None:
    """manifest.json: command line, versions, seed, SHA-256 of inputs and outputs.

    ``inputs`` maps a role to a file path (or to ``"-"`` with text already hashed
    by the caller as ``"sha256:..."``); ``outputs`` are names inside ``out_dir``.
    """
    out_dir = Path(out_dir)
    hashed_inputs = {}
    for role, path in inputs.items():
        if path.startswith("sha256:"):
            hashed_inputs[role] = {"path": "-", "sha256": path[len("sha256:"):]}
        else:
            hashed_inputs[role] = {"path": str(path), "sha256": sha256_file(path)}
    manifest = {
        "command": command,
        "versions": package_versions(),
        "seed": seed,
        "inputs": hashed_inputs,
        "outputs": {name: sha256_file(out_dir / name) for name in sorted(outputs)},
    }
    write_json(out_dir / "manifest.json", manifest)


def check_out_dir(out: str) -> Path:
    if out == "-":
        raise InputError("--out needs a folder, not '-'")
    path = Path(out)
    if path.exists() and not path.is_dir():
        raise InputError(f"--out {out} exists and is not a folder")
    path.mkdir(parents=True, exist_ok=True)
    return path
