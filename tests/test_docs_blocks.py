"""The numbers in docs/ are generated (docs_blocks.py): each block is what its command prints now."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
import docs_blocks  # noqa: E402

FAST = [name for name, block in docs_blocks.BLOCKS.items() if not block.slow]


def test_every_page_block_is_known_and_every_block_is_in_its_page() -> None:
    """The generated markers of the pages and the generator's blocks are the same set."""
    marked = {
        m
        for page in (ROOT / "docs").glob("*.md")
        for m in re.findall(r"<!-- generated: (\S+) -->", page.read_text())
    }
    assert marked == set(docs_blocks.BLOCKS)
    for name in docs_blocks.BLOCKS:
        assert docs_blocks.page_block(name).strip()


@pytest.mark.parametrize("name", FAST)
def test_a_block_is_what_its_command_prints(name: str) -> None:
    """Run the block's command again: the page shows its output to the digit (timings aside)."""
    fresh = docs_blocks.masked(docs_blocks.BLOCKS[name].produce())
    assert fresh == docs_blocks.masked(docs_blocks.page_block(name)), f"python docs_blocks.py {name}"


def test_the_campaign_block_is_the_summary_of_its_recorded_rows() -> None:
    """The example campaign's table and sentences are those of the rows in docs/data/."""
    table = docs_blocks.read_campaign_rows()
    assert len(table) == 600 and set(table["controller"]) == {"smc", "fsmc", "afsmc"}
    assert docs_blocks.campaign_text(table) == docs_blocks.page_block("campaign")
    assert docs_blocks.CAMPAIGN_FIGURE.stat().st_size > 10_000


def test_the_recorded_campaign_rows_are_what_the_runs_give_now() -> None:
    """Sample 0 and the samples of each controller's worst IAE run, simulated again, give the recorded
    status and indices: a change of behaviour cannot leave the campaign's numbers stale."""
    from afsmc.experiments.campaign import load_config
    from afsmc.experiments.campaign.lockstep import run_lockstep
    from afsmc.experiments.campaign.sweep import plan_campaign

    table = docs_blocks.read_campaign_rows()
    worst = {
        int(table["sample"][table["controller"] == c][np.argmax(table["iae"][table["controller"] == c])])
        for c in ("smc", "fsmc", "afsmc")
    }
    plan = plan_campaign(load_config(ROOT / "examples" / "campaign_tracking.toml"))
    specs = [spec for spec in plan.specs if spec.sample in {0, *worst}]
    recorded = {int(r["run"]): r for r in table.rows()}
    for row in run_lockstep(plan.setup, specs):
        old = recorded[int(row["run"])]
        assert row["status"] == old["status"], row["run"]
        for metric in ("iae", "itae", "chattering"):
            assert row[metric] == pytest.approx(old[metric], rel=1e-9), (row["run"], metric)
