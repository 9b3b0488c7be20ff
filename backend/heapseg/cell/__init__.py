"""The simulated work cell: tray on a shaking stage, range sensor, release bin, tool rack, heap of mail."""
