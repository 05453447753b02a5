"""One exception tree for afsmc: every error a user can cause derives from AfsmcError."""

from __future__ import annotations

import difflib
from typing import Any


class AfsmcError(Exception):
    """Base class of every afsmc error."""


class InvalidParameterError(AfsmcError, ValueError):
    """A parameter has the wrong value, shape or type.

    Attributes:
        field: Name of the offending parameter.
        value: The value that was given.
    """

    def __init__(self, field: str, value: Any, expected: str) -> None:
        self.field = field
        self.value = value
        self.expected = expected
        super().__init__(f"{field} must be {expected}; got {value!r}")


class UnknownNameError(AfsmcError, KeyError):
    """A name (scenario, controller, joint, term...) is not one of the known ones."""

    def __init__(
        self, field: str, value: str, known: list[str] | tuple[str, ...], suggest: bool = False
    ) -> None:
        self.field = field
        self.value = value
        self.known = tuple(known)
        close = difflib.get_close_matches(str(value).lower(), self.known, n=1) if suggest else []
        hint = f"; did you mean {close[0]!r}?" if close else ""
        super().__init__(f"unknown {field} {value!r}; known: {', '.join(self.known)}{hint}")

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class FileContentError(AfsmcError):
    """A file or folder the user named is missing or is not what afsmc needs.

    Attributes:
        path: The file or folder.
        reason: What is wrong, with the way out when there is one.
    """

    #: How the message reads; subclasses say what the file should have been.
    template = "{path}: {reason}"

    def __init__(self, path: str, reason: str) -> None:
        self.path = path
        self.reason = reason
        super().__init__(self.template.format(path=path, quoted=repr(path), reason=reason))


class OutputFileError(AfsmcError, OSError):
    """A file afsmc writes cannot be written: a full disk, no permission, a folder that takes no files.

    Attributes:
        path: The file afsmc was writing (never its temporary).
        reason: The system's reason (``No space left on device``).
    """

    def __init__(self, path: str, reason: str) -> None:
        self.path = path
        self.reason = reason
        super().__init__(f"cannot write {path}: {reason}")

    def __str__(self) -> str:  # OSError would format its own (errno, strerror) pair
        return str(self.args[0])


class ModelLoadError(FileContentError):
    """A robot description could not be found or parsed."""

    template = "cannot load robot model {quoted}: {reason}"


class ResultFileError(FileContentError):
    """A file is not a saved afsmc simulation result."""

    template = "{quoted} is not an afsmc result: {reason}"


class SimulationDivergedError(AfsmcError):
    """The closed loop left the admissible state region (non-finite or beyond a bound)."""

    def __init__(self, time: float, reason: str) -> None:
        self.time = time
        self.reason = reason
        super().__init__(f"simulation diverged at t = {time:.4f} s: {reason}")


class InputRangeError(AfsmcError, ValueError):
    """An input of a fuzzy system lies outside its universe and the policy is ``"raise"``.

    Attributes:
        variable: Name of the input variable.
        value: The offending value.
        low: Lower edge of the universe.
        high: Upper edge of the universe.
    """

    def __init__(self, variable: str, value: float, low: float, high: float) -> None:
        self.variable = variable
        self.value = value
        self.low = low
        self.high = high
        super().__init__(f"input {variable} = {value!r} is outside its universe [{low:g}, {high:g}]")


class FisFormatError(AfsmcError):
    """A MATLAB .fis file is malformed: a missing section or field, a wrong count, a bad line.

    Attributes:
        path: The file (or ``"<string>"``).
        line: 1-based line number of the offending line, 0 when it concerns the whole file.
        reason: What is wrong.
    """

    def __init__(self, path: str, line: int, reason: str) -> None:
        self.path = path
        self.line = line
        self.reason = reason
        where = f"{path}:{line}" if line > 0 else path
        super().__init__(f"{where}: {reason}")


class MissingDependencyError(AfsmcError, ImportError):
    """An optional dependency is not installed; the message says what to install.

    Attributes:
        package: The missing distribution (e.g. ``"mujoco"``).
    """

    def __init__(self, package: str, feature: str, install: str) -> None:
        self.package = package
        super().__init__(f"{feature} needs {package}: pip install {install}")


class ViewerError(AfsmcError):
    """The Meshcat viewer could not start or show a result (the message says why)."""


class CompilerError(AfsmcError):
    """Generated C could not be compiled: no C compiler, a cache it cannot write, or the compiler
    refused the code.

    Attributes:
        command: The command that was run (empty when none could be: no compiler, no cache).
        output: What the compiler printed, or why nothing was compiled.
    """

    def __init__(self, command: list[str], output: str) -> None:
        self.command = tuple(command)
        self.output = output
        if not command:
            super().__init__(output)
        else:
            super().__init__(f"C compilation failed ({' '.join(command)}):\n{output.strip()}")
