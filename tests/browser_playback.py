"""An exported page played as on a slow machine, with the readout of every drawn frame recorded.

An exported Meshcat page fetches each of its commands from a ``data:`` URL, so a browser applies
them over several drawn frames when the page is large or the machine is busy, and the animation
plays from the moment its own command is applied. :func:`slow_load` makes that deterministic:
installed before the page's scripts run, it applies the page's commands in their order,
``batch`` per drawn frame, and steps the animation clock by ``step`` seconds per drawn frame (the
page's own three.js mixer still does the playing). Every frame drawn while the animation is
loaded is recorded: the animation's time and the characters each readout cell shows.
"""

from __future__ import annotations

import json
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any

from browser_support import wait_for

#: Scene path of the readout's character cells (afsmc.visualization.readout.PATH).
READOUT = ("Cameras", "default", "rotated", "<object>", "afsmc_time")

_SLOW_LOAD = """
(() => {
  const batch = %(batch)d, step = %(step)r, readout = %(readout)s;
  const original = window.fetch.bind(window);
  const commands = [];
  const record = window.afsmcPlayback = {frames: [], pending: 0};
  let hooked = false;
  const cells = () => {
    let node = viewer.scene_tree;
    for (const name of readout) node = node && node.children[name];
    const shown = [];
    for (const [name, child] of Object.entries(node ? node.children : {})) {
      const [cell, code] = name.slice(1).split("_").map(Number);
      shown[cell] = (shown[cell] || "") + (child.object.visible ? String.fromCharCode(code) : "");
    }
    return Array.from(shown, c => c || "");
  };
  const hook = () => {
    hooked = true;
    let first = true;
    viewer.animator.clock.getDelta = () => { const d = first ? step / 2 : step; first = false; return d; };
    const render = viewer.renderer.render.bind(viewer.renderer);
    viewer.renderer.render = (scene, camera) => {
      const actions = viewer.animator.actions;
      if (actions.length) record.frames.push([actions[0].time, cells()]);
      render(scene, camera);
    };
  };
  window.fetch = (url, ...rest) => {
    if (typeof url !== "string" || !url.startsWith("data:")) return original(url, ...rest);
    if (!hooked) hook();
    let resolve;
    const reply = new Promise(r => { resolve = r; });
    commands.push({body: original(url, ...rest).then(r => r.arrayBuffer()), resolve});
    record.pending = commands.length;
    return reply;
  };
  const release = async () => {
    const group = commands.splice(0, batch);
    const bodies = await Promise.all(group.map(c => c.body));
    group.forEach((c, i) => c.resolve({arrayBuffer: () => Promise.resolve(bodies[i])}));
    record.pending = commands.length;
    requestAnimationFrame(release);
  };
  requestAnimationFrame(release);
})();
"""


@contextmanager
def slow_load(driver: Any, batch: int = 8, step: float = 0.1) -> Iterator[None]:
    """Pages opened inside apply ``batch`` commands per drawn frame; their clock steps ``step`` [s]."""
    source = _SLOW_LOAD % {"batch": batch, "step": step, "readout": json.dumps(list(READOUT))}
    script = driver.execute_cdp_cmd("Page.addScriptToEvaluateOnNewDocument", {"source": source})
    try:
        yield
    finally:
        remove = {"identifier": script["identifier"]}
        driver.execute_cdp_cmd("Page.removeScriptToEvaluateOnNewDocument", remove)


def played_readouts(driver: Any, frames: int) -> list[tuple[float, list[str]]]:
    """Once every command is applied, wait for ``frames`` more drawn frames; then every frame
    drawn with the animation loaded: its time [s] and the characters each cell showed."""
    wait_for(driver, "afsmcPlayback.pending === 0")
    start = int(driver.execute_script("return afsmcPlayback.frames.length"))
    wait_for(driver, f"afsmcPlayback.frames.length >= {start + frames}", timeout=120.0)
    recorded: Sequence[Any] = driver.execute_script("return afsmcPlayback.frames")
    return [(float(t), list(cells)) for t, cells in recorded]
