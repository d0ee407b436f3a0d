#!/usr/bin/env python3
"""The paper's 4 s closed loop on the same three packed FMUs, stepped by fmpy (the tests' own
Gauss-Seidel loop, tests/test_closed_loop.py) and by the master (`master bench`, its loop through
FMI), interleaved in one run: prints both medians and their ratio.

Run it with the project's virtualenv after `scripts/setup.sh` and with the FMUs packed (the master
builds and packs them itself when run inside the workspace):

    .venv/bin/python scripts/bench_fmpy.py [--rounds 7]
"""
import argparse
import os
import pathlib
import re
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent


def master_median_ms(master: list[str], fmu_dir: pathlib.Path, repeats: int) -> float:
    """The median of the master's loop through FMI, as `master bench` prints it (ms)."""
    out = subprocess.run(master + ["bench", "--fmu-dir", str(fmu_dir), "--repeats", str(repeats)],
                         check=True, capture_output=True, text=True).stdout
    m = re.search(r"through FMI[^\n]*median ([0-9.]+) ms", out)
    if not m:
        raise SystemExit(f"master bench printed no FMI median:\n{out}")
    return float(m.group(1))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rounds", type=int, default=7, help="interleaved rounds (default 7)")
    ap.add_argument("--repeats", type=int, default=5, help="master loops per round (default 5)")
    ap.add_argument("--fmu-dir", type=pathlib.Path, default=ROOT / "target" / "fmu")
    args = ap.parse_args()
    if args.rounds < 1 or args.repeats < 1:
        raise SystemExit("--rounds and --repeats must be at least 1")
    master = ["cargo", "run", "--release", "-q", "-p", "master", "--"]
    # The first call builds the master and packs missing FMUs; it is a warm-up, not timed.
    master_median_ms(master, args.fmu_dir, 1)
    os.environ["FMU_DIR"] = str(args.fmu_dir)
    sys.path.insert(0, str(ROOT / "tests"))
    from conftest import Slave  # noqa: E402 (needs FMU_DIR first)
    from test_closed_loop import fmpy_loop  # noqa: E402

    fmus = [args.fmu_dir / f"{name}.fmu" for name in ("it2flc_controller", "delta_robot", "delta_trajectory")]
    for f in fmus:
        if not f.is_file():
            raise SystemExit(f"{f} is missing: run `cargo run --release -p fmu-pack` first")
    n = 4000
    # The tests' loop unpacks and instantiates its three FMUs each time; the master's median is
    # of runs on instances made once. So each round also times fmpy's set-up alone (unpack,
    # instantiate, free), and the stepping is the loop minus that.
    def setup_only():
        start = time.perf_counter()
        for f, name in zip(fmus, ("controller", "plant", "trajectory")):
            Slave(f, name).close()
        return time.perf_counter() - start

    loop_s, setup_s, master_ms = [], [], []
    for r in range(args.rounds):
        start = time.perf_counter()
        _, q, _, _ = fmpy_loop(*fmus, n, {})
        loop_s.append(time.perf_counter() - start)
        if not (abs(q) < 10).all():
            raise SystemExit("the fmpy loop did not stay in range: not a valid run to time")
        setup_s.append(setup_only())
        master_ms.append(master_median_ms(master, args.fmu_dir, args.repeats))
        print(f"round {r + 1}/{args.rounds}: fmpy {1e3 * loop_s[-1]:.1f} ms (set-up {1e3 * setup_s[-1]:.1f}), "
              f"master {master_ms[-1]:.3f} ms", file=sys.stderr)
    whole = 1e3 * statistics.median(loop_s)
    stepping = 1e3 * statistics.median([a - b for a, b in zip(loop_s, setup_s)])
    m = statistics.median(master_ms)
    print(f"closed loop, {n} steps, {args.rounds} interleaved rounds (medians):")
    print(f"  fmpy, the tests' Gauss-Seidel loop:            {whole:.1f} ms")
    print(f"  fmpy, its stepping (minus unpack, instantiate): {stepping:.1f} ms")
    print(f"  master, its loop through FMI:                   {m:.3f} ms")
    print(f"  ratio fmpy stepping / master:                   {stepping / m:.1f}")


if __name__ == "__main__":
    main()
