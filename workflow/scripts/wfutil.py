"""Small helpers shared by the workflow scripts: atomic writes, snapshot reading, errors."""
import contextlib
import glob
import hashlib
import json
import os
import re
import sys
import tempfile


class WorkflowScriptError(Exception):
    """An error with a message that names the file (and key) concerned."""


def fail(prog, message, code=1):
    print(f"{prog}: {message}", file=sys.stderr)
    sys.exit(code)


def _temp_name(path):
    """(prefix, suffix) of atomic_path's temporaries of `path`: .<stem>.<8 random>.tmp<ext>."""
    stem, ext = os.path.splitext(os.path.basename(path))
    return f".{stem}.", f".tmp{ext}"


def stale_temporaries(path):
    """Temporaries of `path` left by a writer that was killed before its rename (a figure
    script killed mid-write): atomic_path's own (.<stem>.XXXXXXXX.tmp<ext>, mkstemp's 8
    characters) and the C++ tools' (.<name>.tmp.<pid>, lib/core/atomic_file.cpp)."""
    folder = os.path.dirname(os.path.abspath(path))
    prefix, suffix = _temp_name(path)
    mine = re.compile(re.escape(prefix) + r"[A-Za-z0-9_]{8}" + re.escape(suffix) + r"\Z")
    tools = re.compile(re.escape("." + os.path.basename(path) + ".tmp.") + r"[0-9]+\Z")
    return sorted(p for p in glob.glob(os.path.join(glob.escape(folder), ".*"))
                  if mine.match(os.path.basename(p)) or tools.match(os.path.basename(p)))


def remove_stale_temporaries(folder):
    """Remove every temporary (of either kind above) directly in `folder`; returns them.
    Only for a folder no live job writes to (the start of a run, under Snakemake's lock)."""
    pat = re.compile(r"\..+(\.[A-Za-z0-9_]{8}\.tmp|\.tmp\.[0-9]+)(\.[^./]*)?\Z")  # + render-movie's .X.tmp.<pid>.mp4
    gone = []
    for p in glob.glob(os.path.join(glob.escape(folder), ".*")):
        if pat.match(os.path.basename(p)) and os.path.isfile(p):
            with contextlib.suppress(FileNotFoundError):
                os.remove(p)
                gone.append(p)
    return sorted(gone)


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path in the target's folder; rename it onto `path` on success.

    Nothing is left at `path` (and the temporary is removed) if the body raises. Temporaries
    of the same target left by an earlier writer that was killed are removed first (the
    workflow runs one job per output, so such a writer is dead)."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    for old in stale_temporaries(path):
        with contextlib.suppress(FileNotFoundError):
            os.remove(old)
    stem, ext = _temp_name(path)
    fd, tmp = tempfile.mkstemp(prefix=stem, suffix=ext, dir=folder)
    os.close(fd)
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; give the file the usual mode
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.remove(tmp)
        raise


def sha256(path):
    """Hex sha256 of a file's bytes (progress records, chain_state.py)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def write_text(path, text):
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())


def write_json(path, obj):
    write_text(path, json.dumps(obj, indent=2, sort_keys=True, allow_nan=False) + "\n")


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise WorkflowScriptError(f"{path}: cannot read JSON: {e}") from None


HISTORY_COLUMNS = [
    "event_index", "time", "n_aggregates", "delta_v", "mean_size", "d32",
    "monomer_fraction", "dimer_fraction", "n_doublings", "outcome",
]


def read_snapshot(path, geometry=False):
    """Root attributes, history table and aggregate sizes of a population snapshot.

    geometry=True adds positions (m) and particle offsets."""
    import h5py
    import numpy as np

    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("format") != "shearagg-population":
                raise WorkflowScriptError(f"{path}: not a shearagg population snapshot (attribute 'format')")
            attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}
            attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in attrs.items()}
            hist = {}
            for c in HISTORY_COLUMNS:
                if c not in f["history"]:
                    raise WorkflowScriptError(f"{path}: missing dataset history/{c}")
                v = f["history"][c][()]
                if c == "outcome":
                    v = [x.decode() if isinstance(x, bytes) else str(x) for x in v]
                hist[c] = v
            off = f["aggregates/particle_offset"][()]
            out = {"attrs": attrs, "history": hist, "sizes": np.diff(off), "ids": f["aggregates/id"][()]}
            if geometry:
                out["offsets"] = off
                out["position"] = f["aggregates/position"][()]
                out["bond_offset"] = f["aggregates/bond_offset"][()]
                out["bond_pairs"] = f["aggregates/bond_pairs"][()]
            return out
    except OSError as e:
        raise WorkflowScriptError(f"{path}: cannot read HDF5 snapshot: {e}") from None
    except KeyError as e:
        raise WorkflowScriptError(f"{path}: missing HDF5 object {e}") from None
