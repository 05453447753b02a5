"""MATLAB Fuzzy Logic Toolbox .fis files: read what MATLAB and fuzzylite write, write MATLAB's layout.

* :mod:`~afsmc.fuzzy.fis.syntax`: sections, fields, numbers and comments, line by line.
* :mod:`~afsmc.fuzzy.fis.reader`: :func:`read_fis`, :func:`parse_fis`, with readfis's tolerance.
* :mod:`~afsmc.fuzzy.fis.writer`: :func:`write_fis`, :func:`format_fis`.
"""

from afsmc.fuzzy.fis.reader import FuzzyInferenceSystem, parse_fis, read_fis
from afsmc.fuzzy.fis.syntax import FisWarning
from afsmc.fuzzy.fis.writer import format_fis, write_fis

__all__ = ["FisWarning", "FuzzyInferenceSystem", "format_fis", "parse_fis", "read_fis", "write_fis"]
