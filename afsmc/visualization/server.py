"""A Meshcat server process on loopback that afsmc starts, owns and stops by its process id.

``meshcat.Visualizer()`` starts a server too, but that server outlives a killed parent, keeps
its ports and serves its web page on every interface; afsmc starts its own with
:class:`MeshcatServer` (all sockets on 127.0.0.1) and always stops it by pid.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from types import TracebackType
from typing import Any

from afsmc.core.exceptions import ViewerError
from afsmc.visualization.loopback_server import PARENT_ENV

INSTALL_HINT = "the Meshcat viewer needs meshcat: pip install meshcat"

_ZMQ = re.compile(r"^zmq_url=(\S+)$", re.MULTILINE)
_WEB = re.compile(r"^web_url=(\S+)$", re.MULTILINE)


def import_meshcat() -> Any:
    """The ``meshcat`` module, or an ImportError with the install hint."""
    try:
        import meshcat
    except ImportError as exc:
        raise ImportError(INSTALL_HINT) from exc
    return meshcat


class MeshcatServer:
    """A ``meshcat.servers.zmqserver`` subprocess serving the viewer on 127.0.0.1.

    Use it as a context manager, or call :meth:`stop`; the process is killed by its pid. It
    also exits by itself when the Python process that started it dies.

    Args:
        zmq_url: ZeroMQ address to bind (``tcp://127.0.0.1:PORT``); ``None`` takes the first
            free port from 6000. A web port is always found from 7000.
        timeout: Seconds to wait for the server to report its addresses [s].

    Raises:
        ImportError: meshcat is not installed (the message has the install hint).
        ViewerError: The server exited before it was ready (a port in use) or timed out.
    """

    def __init__(self, zmq_url: str | None = None, timeout: float = 20.0) -> None:
        import_meshcat()
        self._log = tempfile.NamedTemporaryFile(prefix="afsmc-meshcat-", suffix=".log", delete=False)  # noqa: SIM115
        self.log_path = Path(self._log.name)
        args = [sys.executable, "-u", "-m", "afsmc.visualization.loopback_server"]
        if zmq_url is not None:
            args += ["--zmq-url", zmq_url]
        env = {**os.environ, PARENT_ENV: str(os.getpid())}
        self.process = subprocess.Popen(
            args,
            stdout=self._log,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            env=env,
            start_new_session=True,
        )
        self.pid = self.process.pid
        try:
            self.zmq_url, self.web_url = self._wait_ready(timeout)
        except ViewerError:
            self.stop()
            raise

    def _wait_ready(self, timeout: float) -> tuple[str, str]:
        deadline = time.monotonic() + timeout
        while True:
            text = self.log_path.read_text(errors="replace")
            zmq, web = _ZMQ.search(text), _WEB.search(text)
            if zmq and web:
                return zmq.group(1), web.group(1)
            if self.process.poll() is not None:
                lines = [line for line in text.strip().splitlines() if line.strip()]
                reason = lines[-1] if lines else f"exit code {self.process.returncode}"
                raise ViewerError(f"the meshcat server could not start: {reason}")
            if time.monotonic() > deadline:
                raise ViewerError(f"the meshcat server did not start within {timeout:g} s")
            time.sleep(0.05)

    def visualizer(self) -> Any:
        """A ``meshcat.Visualizer`` connected to this server (its URL banner is not printed)."""
        meshcat = import_meshcat()
        with contextlib.redirect_stdout(io.StringIO()):
            return meshcat.Visualizer(zmq_url=self.zmq_url)

    @property
    def running(self) -> bool:
        """True while the server process is alive."""
        return self.process.poll() is None

    def stop(self) -> None:
        """Kill the server by its process id and wait for it; safe to call twice."""
        if self.process.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.kill(self.pid, signal.SIGKILL)
            self.process.wait(timeout=10)
        self._log.close()
        with contextlib.suppress(OSError):
            self.log_path.unlink()

    def __enter__(self) -> MeshcatServer:
        return self

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.stop()
