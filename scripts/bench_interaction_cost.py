#!/usr/bin/env python3
"""The cost of the interaction force (issue 3's performance target).

Steps the 50 653-particle cube of scenes/cube_to_sphere.toml with its pairwise force and with
`interaction[0].c=0` (no force, no R-list), alternating, so that both see the same drift of a
shared machine. Prints each round's ms/step (neighbour stage / pressure loop), its ratio, and
the ratio of the fastest rounds (the least disturbed ones).

    python3 scripts/bench_interaction_cost.py [--rounds 6] [--threads 2] [SPHRS_BINARY ...]

With several binaries (an older build copied aside, say) each round runs every one with the
force, then the first without it. Without any, it builds and uses target/release/sphrs.
"""

import argparse
import json
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parent.parent
CUBE = ["--set", "fluid[0].shape.min=[-0.185,-0.185,-0.185]", "--set", "fluid[0].shape.max=[0.185,0.185,0.185]"]


def bench(binary, threads, extra=()):
    command = [binary, "bench", "scenes/cube_to_sphere.toml", "--steps", "15", "--warmup", "5"]
    command += ["--threads", str(threads), *CUBE, *extra, "--json"]
    out = json.loads(subprocess.run(command, cwd=ROOT, check=True, capture_output=True, text=True).stdout)
    return out["ms_per_step"], out["neighbours_ms"], out["pressure_ms"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=6)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("binaries", nargs="*")
    args = parser.parse_args()
    binaries = args.binaries
    if not binaries:
        subprocess.run(["cargo", "build", "--release", "--quiet"], cwd=ROOT, check=True)
        binaries = [str(ROOT / "target/release/sphrs")]
    fastest = {}
    for r in range(1, args.rounds + 1):
        cells = []
        for b in binaries:
            ms, nb, pr = bench(b, args.threads)
            fastest[b] = min(fastest.get(b, ms), ms)
            cells.append(f"{b}: {ms:.1f} ({nb:.1f} / {pr:.1f})")
        ms0, nb0, pr0 = bench(binaries[0], args.threads, ["--set", "interaction[0].c=0"])
        fastest[None] = min(fastest.get(None, ms0), ms0)
        ratio = ms / ms0
        print(f"round {r}: " + " | ".join(cells) + f" | c=0: {ms0:.1f} ({nb0:.1f} / {pr0:.1f}) | ratio {ratio:.2f}",
              flush=True)
    print("ms/step (neighbour stage / pressure loop, ms); the ratio is the last binary's")
    for b in binaries:
        print(f"fastest rounds: {b} {fastest[b]:.1f} ms/step with the force, {fastest[None]:.1f} without: "
              f"{fastest[b] / fastest[None]:.2f}x")


if __name__ == "__main__":
    main()
