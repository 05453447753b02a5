"""The designed controller as dependency-free C99, checked in the simulator's loop (docs/deploy.md).

* :func:`export_controller` (:mod:`~afsmc.export.library`): the files of one design's controller
  (the control step, its numbers, the robot's dynamics from :mod:`afsmc.codegen`, the fixed-rate
  UDP loop, CMake and make files, a manifest); ``afsmc export`` writes them.
* :class:`ControllerLibrary` and :func:`library_controller` (:mod:`~afsmc.export.binding`): an
  exported folder compiled and called through ctypes, and run as a run's controller
  (``afsmc run --controller-library DIR``, ``run_scenario(controller_library=DIR)``).
"""

from afsmc.export.binding import ControllerLibrary, LibraryController, library_controller, library_loop
from afsmc.export.library import MANIFEST, ExportedLibrary, export_controller

__all__ = [
    "MANIFEST",
    "ControllerLibrary",
    "ExportedLibrary",
    "LibraryController",
    "export_controller",
    "library_controller",
    "library_loop",
]
