"""Costs of the Python package against its floors, measured side by side in one process.

1. Reading ``positions`` of ~200k particles against a plain memcpy of the same bytes
   (``numpy.copy`` of an array of the same shape: allocation plus memcpy). The engine keeps
   particles in grid order, so a read is one pass that writes them in id order into the
   buffer numpy then owns: the claim is "no more than one memory copy".
2. ``step`` driven from Python (one ``sim.step()`` call per step) against the same steps
   driven from Rust (``sim.step(n)``, whose loop runs in Rust) on two identical simulations,
   in short alternating blocks so that machine noise hits both (the ratio is the median of
   the pairs); and, when the release binary is built, ``sphrs bench`` (a separate Rust
   process) on the same scene, before and after.

    python crates/sph-py/bench/bench_python.py            # about 2 minutes on 2 cores
    python crates/sph-py/bench/bench_python.py --quick    # smaller, for a smoke test

Prints a Markdown table (docs/performance.md, section "Python").
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import sphrs

ROOT = Path(__file__).resolve().parents[3]
TANK = ROOT / "scenes" / "hydrostatic_tank.toml"
DAM = ROOT / "scenes" / "dam_break.toml"


def best_and_median(fn: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Best and median wall time of ``fn`` in seconds."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times), statistics.median(times)


def bench_read(spacing: float, repeats: int) -> None:
    # Finer spacing needs a shorter step (the CFL bound scales with Δx).
    scene = sphrs.Scene.load(TANK, set={"simulation.particle_spacing": spacing, "simulation.substeps": 40})
    sim = sphrs.Simulation(scene)
    sim.step(2)  # particles in grid order, not in id order
    x = sim.positions
    nbytes = x.nbytes
    rows = [
        ("sim.positions (one pass into the numpy buffer)", best_and_median(lambda: sim.positions, repeats)),
        ("numpy.copy of the same (n, 3) float32 array", best_and_median(lambda: np.copy(x), repeats)),
        ("sim.velocities", best_and_median(lambda: sim.velocities, repeats)),
        ("sim.pressures (n,) float32", best_and_median(lambda: sim.pressures, repeats)),
        ("sim.particles() (every array, engine snapshot)", best_and_median(lambda: sim.particles(), repeats)),
    ]
    print(f"\n### Reading particle data: {sim.n_particles} fluid particles, positions = {nbytes / 1e6:.2f} MB\n")
    print("| what | best ms | median ms | ÷ memcpy (median) |")
    print("|---|---|---|---|")
    memcpy = rows[1][1][1]
    for name, (best, median) in rows:
        print(f"| {name} | {best * 1e3:.3f} | {median * 1e3:.3f} | {median / memcpy:.2f} |")


def bench_step(scene: sphrs.Scene, label: str, blocks: int, block_steps: int, warmup: int) -> None:
    # The CLI runs in a process of its own, so it cannot alternate with the blocks below: it
    # runs before and after them, which shows how much the machine drifted meanwhile.
    cli_before = cli_bench(scene, blocks * block_steps, warmup)
    from_python = sphrs.Simulation(scene)
    from_rust = sphrs.Simulation(scene)
    from_python.step(warmup)
    from_rust.step(warmup)
    py_times, rust_times = [], []

    def python_block() -> None:
        t = time.perf_counter()
        for _ in range(block_steps):
            from_python.step()
        py_times.append(time.perf_counter() - t)

    def rust_block() -> None:
        t = time.perf_counter()
        from_rust.step(block_steps)
        rust_times.append(time.perf_counter() - t)

    # Short blocks in pairs, the order swapped every pair: a burst of load from elsewhere hits
    # one pair, and the median of the pairs' ratios ignores it.
    for b in range(blocks):
        first, second = (python_block, rust_block) if b % 2 == 0 else (rust_block, python_block)
        first()
        second()
    # Same scene, same steps: the two runs must have done the same work.
    assert from_python.steps == from_rust.steps
    np.testing.assert_array_equal(from_python.positions, from_rust.positions)
    py_ms = sum(py_times) / (blocks * block_steps) * 1e3
    rust_ms = sum(rust_times) / (blocks * block_steps) * 1e3
    ratio = statistics.median(p / r for p, r in zip(py_times, rust_times))
    cli_after = cli_bench(scene, blocks * block_steps, warmup)
    n = from_python.n_particles
    print(
        f"| {label} | {n} | {blocks * block_steps} | {py_ms:.3f} | {rust_ms:.3f} | {ratio:.3f} "
        f"| {cli_before} / {cli_after} |"
    )


def cli_bench(scene: sphrs.Scene, steps: int, warmup: int) -> str:
    """ms/step of `sphrs bench` on the same scene, or why not."""
    exe = ROOT / "target" / "release" / "sphrs"
    if not exe.exists():
        return "– (no target/release/sphrs)"
    path = ROOT / "target" / "bench_python_scene.json"
    path.write_text(scene.to_json())
    out = subprocess.run(
        [str(exe), "bench", str(path), "--steps", str(steps), "--warmup", str(warmup), "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    return f"{json.loads(out.stdout)['ms_per_step']:.3f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes, fewer repeats")
    args = parser.parse_args()
    print(
        f"sphrs {sphrs.__version__}, Python {platform.python_version()}, numpy {np.__version__}, {os.cpu_count()} cores"
    )
    # 0.5 m / 64: 64 × 51 × 64 = 208 896 particles (quick: 0.5 / 30, 21 600).
    bench_read(0.5 / (30 if args.quick else 64), repeats=10 if args.quick else 40)
    print("\n### step from Python against step from Rust (ms per step)\n")
    print(
        "| scene | fluid particles | steps | Python loop of sim.step() | sim.step(n), loop in Rust | Python ÷ Rust (median of pairs) | sphrs bench (CLI), before / after |"
    )
    print("|---|---|---|---|---|---|---|")
    small = sphrs.Scene.load(TANK, set={"simulation.particle_spacing": 0.05})
    bench_step(small, "hydrostatic tank, Δx = 0.05", blocks=10 if args.quick else 40, block_steps=10, warmup=10)
    if args.quick:
        dam = sphrs.Scene.load(DAM, set={"simulation.particle_spacing": 0.085})
        bench_step(dam, "dam break, Δx = 0.085", blocks=6, block_steps=2, warmup=5)
    else:
        dam = sphrs.Scene.load(DAM)
        bench_step(dam, "dam break (scenes/dam_break.toml)", blocks=30, block_steps=2, warmup=10)


if __name__ == "__main__":
    main()
