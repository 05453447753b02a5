"""Errors of campaigns and tuning; all derive from :class:`afsmc.core.exceptions.AfsmcError`."""

from __future__ import annotations

from collections.abc import Iterable

from afsmc.core.exceptions import AfsmcError, FileContentError


class ConfigError(AfsmcError, ValueError):
    """A campaign or preset file is not valid.

    Attributes:
        source: The file (or ``"<dict>"``) the configuration came from.
        field: Dotted name of the offending entry, e.g. ``"uncertain.payload.high"``.
        detail: What is wrong.
    """

    def __init__(self, source: str, field: str, detail: str) -> None:
        self.source = source
        self.field = field
        self.detail = detail
        where = f"{field}: " if field else ""
        super().__init__(f"{source}: {where}{detail}")


class UnknownKeyError(ConfigError):
    """A configuration table has a key that is not one of the allowed ones.

    Attributes:
        key: The unknown key.
        allowed: The keys that this table accepts.
    """

    def __init__(self, source: str, table: str, key: str, allowed: Iterable[str]) -> None:
        self.key = key
        self.allowed = tuple(sorted(allowed))
        name = f"[{table}]" if table else "the top level"
        super().__init__(
            source, "", f"unknown key {key!r} in {name}; allowed: {', '.join(self.allowed) or '(none)'}"
        )


class SchedulerUnavailableError(AfsmcError, ConnectionError):
    """A Dask scheduler did not answer, or has no workers, within the timeout.

    Attributes:
        address: The scheduler address that was tried.
        timeout: How long afsmc waited [s].
    """

    def __init__(self, address: str, timeout: float, reason: str) -> None:
        self.address = address
        self.timeout = timeout
        self.reason = reason
        super().__init__(f"Dask scheduler {address!r} {reason} within {timeout:g} s")


class ResultStoreError(FileContentError):
    """A campaign's results file cannot be created, continued or read."""


class CampaignError(AfsmcError):
    """A campaign stopped for a reason other than the runs themselves (the cluster failed)."""
