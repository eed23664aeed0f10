# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the tron authors
"""Compiling and caching tron.symbolic's generated libraries.

A library is cached on disk under a key, the SHA-256 of the model's canonical text, the
compiler (its path and version) and the flags, as KEY.so next to KEY.sha256 (the digest of the
library's bytes, written after it) and KEY.cpp (its source). A cached library is loaded only
when its bytes match the digest and it reports the ABI version and key it was built for;
anything else (a truncated, overwritten or foreign file) is rebuilt, never loaded. Files are
written to temporaries and renamed into place, so concurrent processes never see half a file.
The counters of cache_info() say what happened (the tests use them, not timings)."""
import hashlib
import os
import pathlib
import shlex
import shutil
import subprocess
import tempfile
import threading

from . import symbolic_codegen as codegen

#: Flags every library is compiled with (no -ffast-math: the code must round as written).
BASE_FLAGS = ("-std=c++17", "-O2", "-fno-math-errno", "-fPIC", "-shared")

_stats = {"generated": 0, "compiled": 0, "loaded": 0, "rebuilt": 0}
_lock = threading.Lock()
_compiler_versions = {}


class CompilerNotFound(RuntimeError):
    """No C++ compiler to build a symbolic model with."""


def cache_info():
    """Counters since the process started (or reset_cache_info()): 'generated' (C++ sources
    written from SymPy), 'compiled', 'loaded' (cached libraries loaded from disk) and 'rebuilt'
    (cache entries found corrupt or foreign and compiled again)."""
    with _lock:
        return dict(_stats)


def reset_cache_info():
    with _lock:
        for key in _stats:
            _stats[key] = 0


def count(what):
    with _lock:
        _stats[what] += 1


def cache_dir(directory=None):
    """The cache directory: `directory`, else $TRON_CACHE_DIR, else $XDG_CACHE_HOME/tron, else
    ~/.cache/tron (created when missing)."""
    if directory is None:
        directory = os.environ.get("TRON_CACHE_DIR")
    if directory is None:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        directory = os.path.join(base, "tron")
    path = pathlib.Path(directory)
    path.mkdir(parents=True, exist_ok=True)
    return path


def find_compiler(compiler=None):
    """(path, version line) of `compiler`, else $CXX, else the first of c++, g++, clang++ on
    PATH; CompilerNotFound saying what to install otherwise."""
    candidates = [compiler] if compiler else ([os.environ["CXX"]] if os.environ.get("CXX") else
                                              ["c++", "g++", "clang++"])
    for candidate in candidates:
        words = shlex.split(candidate)
        path = shutil.which(words[0]) if words else None
        if path is None:
            continue
        key = (path, tuple(words[1:]))
        if key not in _compiler_versions:
            try:
                run = subprocess.run([path, *words[1:], "--version"], capture_output=True,
                                     text=True, timeout=60)
            except (OSError, subprocess.SubprocessError):
                continue
            if run.returncode != 0:
                continue
            _compiler_versions[key] = (run.stdout.strip().splitlines() or [""])[0]
        return [path, *words[1:]], _compiler_versions[key]
    looked = ", ".join(candidates)
    raise CompilerNotFound(
        f"tron.symbolic: no C++ compiler found (looked for {looked}): a symbolic model is "
        "compiled to C++ once and cached. Install one (Debian: apt-get install g++, or "
        "build-essential) or point $CXX (or compiler=) at one.")


def flags_for(extra):
    """The compile flags: BASE_FLAGS, then $TRON_SYMBOLIC_CXXFLAGS, then `extra`."""
    flags = list(BASE_FLAGS)
    flags += shlex.split(os.environ.get("TRON_SYMBOLIC_CXXFLAGS", ""))
    flags += list(extra or ())
    return flags


def cache_key(spec_hash, compiler, version, flags):
    text = "\n".join([spec_hash, " ".join(compiler), version, " ".join(flags)])
    return hashlib.sha256(text.encode()).hexdigest()[:40]


def _digest(path):
    return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()


def _write_atomically(path, data):
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    with os.fdopen(fd, "wb") as out:
        out.write(data)
    os.replace(tmp, path)


def _load_cached(paths, key, load):
    """The loaded library when a valid cache entry exists, None when there is none; a corrupt
    or foreign entry is removed (and None returned) so that it gets rebuilt."""
    so, digest = paths["so"], paths["sha256"]
    if not so.exists() or not digest.exists():
        return None
    try:
        valid = digest.read_text().strip() == _digest(so)
        library = load(str(so), key) if valid else None
    except (OSError, ValueError):
        library = None
    if library is None:
        count("rebuilt")
        for path in (so, digest):
            try:
                path.unlink()
            except FileNotFoundError:
                pass
        return None
    count("loaded")
    return library


def _compile(source, paths, compiler, flags):
    directory = paths["so"].parent
    with tempfile.TemporaryDirectory(dir=directory, prefix="build-") as tmp:
        cpp = pathlib.Path(tmp) / "model.cpp"
        cpp.write_text(source)
        output = pathlib.Path(tmp) / "model.so"
        command = [*compiler, *flags, str(cpp), "-o", str(output)]
        run = subprocess.run(command, capture_output=True, text=True)
        if run.returncode != 0:
            raise RuntimeError("tron.symbolic: compiling the generated model failed:\n" +
                               " ".join(command) + "\n" + run.stderr[-4000:])
        data = output.read_bytes()
    _write_atomically(paths["cpp"], source.encode())
    _write_atomically(paths["so"], data)
    _write_atomically(paths["sha256"], hashlib.sha256(data).hexdigest().encode())
    count("compiled")


def build(name, spec_hash, make_source, load, directory=None, compiler=None, flags=None):
    """The library of a model, from the cache or compiled: `make_source()` gives its C++ (with
    codegen.KEY_PLACEHOLDER for the key), `load(path, key)` loads a file (raising ValueError
    when it is not a valid library of that key). Returns (library, key)."""
    compiler, version = find_compiler(compiler)
    all_flags = flags_for(flags)
    key = cache_key(spec_hash, compiler, version, all_flags)
    stem = "".join(c if c.isalnum() or c in "-_" else "_" for c in name)[:40] or "model"
    base = cache_dir(directory) / f"{stem}-{key}"
    paths = {ext: base.with_name(base.name + "." + ext) for ext in ("so", "sha256", "cpp")}
    library = _load_cached(paths, key, load)
    if library is not None:
        return library, key
    source = make_source()
    _compile(source.replace(codegen.KEY_PLACEHOLDER, key), paths, compiler, all_flags)
    return load(str(paths["so"]), key), key
