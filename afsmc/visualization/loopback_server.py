"""``python -m afsmc.visualization.loopback_server``: meshcat's server, on 127.0.0.1 only.

``meshcat.servers.zmqserver`` binds its ZeroMQ socket to 127.0.0.1 but its web server to
every interface; this entry point runs the same server with the web port on loopback too.
When ``AFSMC_MESHCAT_PARENT`` names a process id, the server also exits once that process is
gone, so a killed Python session (or Jupyter kernel) leaves no server holding its ports.
"""

from __future__ import annotations

import os
import threading
import time
from typing import Any

LOOPBACK = "127.0.0.1"
#: Environment variable with the process id the server lives no longer than.
PARENT_ENV = "AFSMC_MESHCAT_PARENT"


def _exit_with_parent(parent: int, period: float = 0.5) -> None:
    """Exit this process as soon as ``parent`` is no longer its parent (it died)."""
    while os.getppid() == parent:
        time.sleep(period)
    os._exit(0)


def main() -> None:
    """Run meshcat's ZeroMQ/WebSocket bridge with every listening socket on 127.0.0.1."""
    import tornado.web
    from meshcat.servers import zmqserver

    parent = os.environ.get(PARENT_ENV, "")
    if parent.isdigit():
        threading.Thread(target=_exit_with_parent, args=(int(parent),), daemon=True).start()

    listen = tornado.web.Application.listen

    def on_loopback(self: tornado.web.Application, port: int, *args: Any, **kwargs: Any) -> Any:
        kwargs["address"] = LOOPBACK
        return listen(self, port, *args, **kwargs)

    setattr(tornado.web.Application, "listen", on_loopback)  # noqa: B010 - patch a method
    zmqserver.main()


if __name__ == "__main__":  # pragma: no cover - run as a subprocess
    main()
