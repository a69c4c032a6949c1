"""`step` and `advance_frames` release the GIL: a second Python thread keeps running while
they compute. Measured with a ticker thread that records a timestamp about every millisecond;
a negative control (a native call that holds the GIL) shows the measurement can tell."""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Callable

import pytest
import sphrs
from conftest import TANK

#: Ticks near the edges of a call are not counted: the ticker may run just before the call
#: takes the GIL or just after it returns it.
EDGE_S = 0.02


def min_ticks(window_ms: float) -> int:
    """Ticks that prove the GIL was free: with it held a second thread makes none at all
    (the negative control), free it makes about one per ms (0.6–0.8 measured on 2 cores, the
    step's own threads competing). One in 20 leaves room for a machine loaded by other work."""
    return max(20, int(window_ms / 20))


def ticks_during(call: Callable[[], object]) -> tuple[int, float]:
    """How many ticks a second thread made strictly inside ``call``, and the call's duration."""
    ticks: list[float] = []
    stop = threading.Event()

    def ticker() -> None:
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    time.sleep(0.05)
    start = time.perf_counter()
    call()
    end = time.perf_counter()
    stop.set()
    t.join()
    inside = sum(1 for x in ticks if start + EDGE_S < x < end - EDGE_S)
    return inside, end - start


def test_a_second_thread_runs_while_step_runs() -> None:
    sim = sphrs.Simulation(TANK)  # 6400 fluid particles: a few ms per step
    sim.step()
    inside, duration = ticks_during(lambda: sim.step(100))
    window_ms = (duration - 2 * EDGE_S) * 1e3
    print(f"\nGIL: {inside} ticks of a 1 ms ticker during a {duration * 1e3:.0f} ms step(100)")
    assert duration > 0.2, "the step must be long enough to measure"
    assert inside >= min_ticks(window_ms)


def test_a_second_thread_runs_while_frames_advance() -> None:
    sim = sphrs.Simulation(TANK)
    inside, duration = ticks_during(lambda: sim.advance_frames(6))
    print(f"\nGIL: {inside} ticks during a {duration * 1e3:.0f} ms advance_frames(6)")
    assert inside >= min_ticks((duration - 2 * EDGE_S) * 1e3)


def test_the_measurement_sees_a_call_that_holds_the_gil() -> None:
    inside, duration = ticks_during(lambda: sphrs._sphrs._spin_holding_gil(0.4))
    print(f"\nGIL held: {inside} ticks during a {duration * 1e3:.0f} ms native spin")
    assert duration >= 0.4 and inside == 0


def test_ctrl_c_interrupts_a_long_step() -> None:
    """SIGINT during a long detached `step(n)` raises KeyboardInterrupt soon after; the steps
    done stay done."""
    sim = sphrs.Simulation(TANK)
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        sim.step(10**9)
    elapsed = time.perf_counter() - start
    timer.join()
    print(f"\nCtrl-C: step(10**9) stopped after {elapsed * 1e3:.0f} ms, {sim.steps} steps done")
    assert 0 < sim.steps < 10**9 and elapsed < 2.0
    sim.step()  # still usable
