"""Shared by the hostile tests: a small file system of their own."""
import contextlib
import os
import subprocess

import pytest


@contextlib.contextmanager
def small_tmpfs(folder, size):
    """A tmpfs of `size` (e.g. "600k") mounted at folder/small for the block, then unmounted;
    skips the test where it cannot be mounted (needs root and mount permission)."""
    mnt = os.path.join(str(folder), "small")
    os.mkdir(mnt)
    if subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", mnt],
                      capture_output=True).returncode != 0:
        pytest.skip("cannot mount a small tmpfs here (needs root and mount permission)")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", mnt])
