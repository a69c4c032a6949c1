"""Checkpoints from Python: `save_checkpoint` and `Simulation.from_checkpoint` continue a run bit for
bit on the CPU (the same state as stepping straight on), after a user's own change of velocities
too, and refuse a file that is not a checkpoint or is damaged."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import sphrs

from conftest import ROOT

EVERYTHING = ROOT / "tests" / "data" / "everything.toml"


def state(sim: sphrs.Simulation) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return sim.positions, sim.velocities, sim.ids


def test_a_resumed_simulation_steps_bit_for_bit(tmp_path: Path) -> None:
    sim = sphrs.Simulation(EVERYTHING)
    sim.advance_frames(3)
    # A user's own change before the checkpoint is part of the state it holds.
    sim.velocities = sim.velocities * 0.5
    path = tmp_path / "run.sphrs"
    sim.save_checkpoint(path)
    resumed = sphrs.Simulation.from_checkpoint(path)
    assert (resumed.time, resumed.frame, resumed.steps) == (sim.time, sim.frame, sim.steps)
    for a, b in zip(state(sim), state(resumed)):
        assert np.array_equal(a, b)
    sim.advance_frames(4)
    resumed.advance_frames(4)
    for a, b in zip(state(sim), state(resumed)):
        assert a.tobytes() == b.tobytes()
    assert sim.stats()["bodies"] == resumed.stats()["bodies"]
    print(f"{sim.n_particles} particles, identical after 4 frames from the checkpoint at frame 3")


def test_a_bad_checkpoint_raises_checkpoint_error(tmp_path: Path, tank: sphrs.Simulation) -> None:
    not_one = tmp_path / "frame.ply"
    tank.export_ply(not_one)
    with pytest.raises(sphrs.CheckpointError, match="not an sphrs checkpoint"):
        sphrs.Simulation.from_checkpoint(not_one)
    good = tmp_path / "tank.sphrs"
    tank.save_checkpoint(good)
    data = bytearray(good.read_bytes())
    data[len(data) // 2] ^= 1
    damaged = tmp_path / "damaged.sphrs"
    damaged.write_bytes(bytes(data))
    with pytest.raises(sphrs.CheckpointError, match="damaged"):
        sphrs.Simulation.from_checkpoint(damaged)
    assert issubclass(sphrs.CheckpointError, sphrs.SphError)
    with pytest.raises(sphrs.CheckpointError, match="cannot read"):
        sphrs.Simulation.from_checkpoint(tmp_path / "missing.sphrs")
    with pytest.raises(OSError):
        tank.save_checkpoint(tmp_path / "no" / "such" / "dir.sphrs")
