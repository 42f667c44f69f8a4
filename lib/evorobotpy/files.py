"""Atomic file writes: a reader, or a run killed mid-save, never sees half a file.

The data go to a temporary file in the same folder, which then replaces the target in
one rename. (No fsync: a killed process loses nothing the kernel already holds.)
"""
import io
import os
import tempfile

import numpy as np

from evorobotpy.errors import UsageError


def _atomic_write_bytes(path, data):
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-", suffix=os.path.basename(path))
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def save_npy(path, array):
    buffer = io.BytesIO()
    np.save(buffer, np.asarray(array))
    _atomic_write_bytes(path, buffer.getvalue())


def save_npz(path, **arrays):
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    _atomic_write_bytes(path, buffer.getvalue())


def save_text(path, text):
    _atomic_write_bytes(path, text.encode())


def load_floats(path, what):
    """A float array saved with numpy, or a one-line UsageError naming `what` was expected."""
    if not os.path.isfile(path):
        raise UsageError(f"the {what} {path} does not exist")
    try:
        values = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as err:
        raise UsageError(f"{path} is not a {what} ({err})") from None
    if values.dtype.kind != "f":
        raise UsageError(f"{path} is not a {what}: it holds {values.dtype} values")
    return values
