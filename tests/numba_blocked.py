"""The start of a script for a subprocess in which ``import numba`` fails: a broken install."""

from __future__ import annotations

#: Python source that blocks numba's import; the test's own code follows it.
BLOCK_NUMBA = """
import sys


class Block:
    def find_spec(self, name, path=None, target=None):
        if name == "numba" or name.startswith("numba."):
            raise ImportError("numba blocked")


sys.meta_path.insert(0, Block())
"""
