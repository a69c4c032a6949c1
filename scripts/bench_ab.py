#!/usr/bin/env python3
"""Two builds of sphrs side by side: `sphrs bench` of the dam break (48 778 particles) and of
the 50 653-particle cube of scenes/cube_to_sphere.toml with its pairwise force, A and B in
alternating rounds (A B, then B A, …) so that both see the same drift of a shared machine.
Prints every round's ms/step and each build's median, and B's median over A's.

    python3 scripts/bench_ab.py OLD_SPHRS NEW_SPHRS [--rounds 5] [--threads 2]
"""

import argparse
import json
import pathlib
import statistics
import subprocess

ROOT = pathlib.Path(__file__).resolve().parent.parent
CASES = {
    "dam break 48 778": ["scenes/dam_break.toml", "--steps", "40", "--warmup", "5"],
    "cube → sphere 50 653, interaction on": [
        "scenes/cube_to_sphere.toml",
        "--set", "fluid[0].shape.min=[-0.185,-0.185,-0.185]",
        "--set", "fluid[0].shape.max=[0.185,0.185,0.185]",
        "--steps", "15", "--warmup", "5",
    ],
}


def ms_per_step(binary, case, threads):
    command = [binary, "bench", *CASES[case], "--threads", str(threads), "--json"]
    out = subprocess.run(command, cwd=ROOT, check=True, capture_output=True, text=True).stdout
    return json.loads(out)["ms_per_step"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", help="the first build's sphrs binary (e.g. the old one)")
    parser.add_argument("b", help="the second build's sphrs binary")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    for case in CASES:
        times = {args.a: [], args.b: []}
        print(f"{case} (ms/step):")
        for r in range(args.rounds):
            order = [args.a, args.b] if r % 2 == 0 else [args.b, args.a]
            for binary in order:
                times[binary].append(ms_per_step(binary, case, args.threads))
            print(f"  round {r + 1}: A {times[args.a][-1]:.1f}  B {times[args.b][-1]:.1f}", flush=True)
        a, b = statistics.median(times[args.a]), statistics.median(times[args.b])
        print(f"  medians: A {a:.1f}  B {b:.1f}  B/A {b / a:.3f}")


if __name__ == "__main__":
    main()
