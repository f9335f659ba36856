"""A disk cache for what the symbolic statement derives (``linearize``):
sympy's differentiation is seconds of every fresh process (a CLI run, a
worker of a process pool, a notebook kernel); unpickling its result is
milliseconds.  The key is a digest of this package's source and of the
sympy and Python versions, so an edited statement is a new file, never a
stale result."""
from __future__ import annotations

import hashlib
import os
import pickle
import sys
import tempfile
from pathlib import Path

import sympy as sp


def cache_dir() -> Path:
    """Where derived symbolic results are kept: ``$SHEARBAND_CACHE``, else
    ``$XDG_CACHE_HOME/shearband-spectral`` (``~/.cache/shearband-spectral``)."""
    root = os.environ.get("SHEARBAND_CACHE")
    if root:
        return Path(root)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "shearband-spectral"


def _source_digest() -> str:
    """A digest of everything the derivation depends on: the source of this
    package (the statement of the equations and their linearization), the
    sympy and Python versions.  A change to any of them is a new cache file,
    never a stale result."""
    h = hashlib.sha256()
    for f in sorted(Path(__file__).parent.glob("*.py")):
        h.update(f.name.encode() + b"\0" + f.read_bytes())
    h.update(sp.__version__.encode() + sys.version.encode())
    return h.hexdigest()[:20]


def package_digest() -> str:
    """A digest of the whole package's source (every module under
    ``shearband_spectral``) and the Python version: for results that depend on
    more than the statement of the equations (a figure's data)."""
    h = hashlib.sha256()
    root = Path(__file__).resolve().parents[1]
    for f in sorted(root.rglob("*.py")):
        h.update(str(f.relative_to(root)).encode() + b"\0" + f.read_bytes())
    h.update(sys.version.encode())
    return h.hexdigest()[:20]


def disk_cache(name: str, derive, directory=None, digest=None):
    """``derive()``, pickled under ``directory`` (default ``cache_dir()``) by
    ``name`` and ``digest`` (default: the statement's source digest); a
    missing, unreadable or foreign file is derived again (and rewritten
    atomically when the directory is writable)."""
    try:
        root = cache_dir() if directory is None else Path(directory)
        path = root / f"{name}-{_source_digest() if digest is None else digest}.pkl"
    except (OSError, RuntimeError):     # no home directory to be found: no disk cache
        return derive()
    try:
        with open(path, "rb") as fh:
            stored = pickle.load(fh)
        if isinstance(stored, dict) and stored.get("name") == name:
            return stored["value"]
    except Exception:           # absent, truncated, or written by another version: derive again
        pass
    value = derive()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".tmp-")
        with os.fdopen(fd, "wb") as fh:
            pickle.dump({"name": name, "value": value}, fh, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, path)
    except OSError:             # a read-only home: keep the in-process cache only
        pass
    return value


__all__ = ["cache_dir", "disk_cache", "package_digest"]
