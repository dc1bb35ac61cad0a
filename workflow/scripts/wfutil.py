"""Small helpers shared by the workflow scripts: atomic writes, snapshot reading, errors."""
import contextlib
import json
import os
import sys
import tempfile


class WorkflowScriptError(Exception):
    """An error with a message that names the file (and key) concerned."""


def fail(prog, message, code=1):
    print(f"{prog}: {message}", file=sys.stderr)
    sys.exit(code)


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path in the target's folder; rename it onto `path` on success.

    Nothing is left at `path` (and the temporary is removed) if the body raises."""
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    base = os.path.basename(path)
    stem, ext = os.path.splitext(base)
    fd, tmp = tempfile.mkstemp(prefix=f".{stem}.", suffix=f".tmp{ext}", dir=folder)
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
