"""What a result says: tracking and chattering indices, and figures of a run (matplotlib on demand)."""
