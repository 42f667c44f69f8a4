"""evorobotpy.files: atomic saves that a reader can load, with the usual permissions."""
import io
import os
import stat

import numpy as np
import pytest

from evorobotpy import files


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600)])
def test_saved_files_get_the_permissions_of_a_plain_open(tmp_path, umask, mode):
    previous = os.umask(umask)
    try:
        files.save_npy(str(tmp_path / "a.npy"), np.arange(3.0))
        files.save_npz(str(tmp_path / "b.npz"), x=np.arange(2))
    finally:
        os.umask(previous)
    for name in ("a.npy", "b.npz"):
        assert stat.S_IMODE(os.stat(tmp_path / name).st_mode) == mode, name


def test_save_npy_writes_the_bytes_of_numpy_save_and_leaves_no_temporary_file(tmp_path):
    array = np.linspace(-1.0, 1.0, 7)
    expected = io.BytesIO()
    np.save(expected, array)
    files.save_npy(str(tmp_path / "x.npy"), array)
    files.save_npy(str(tmp_path / "x.npy"), array)   # replacing an existing file
    assert (tmp_path / "x.npy").read_bytes() == expected.getvalue()
    assert os.listdir(tmp_path) == ["x.npy"]
