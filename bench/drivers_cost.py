#!/usr/bin/env python3
"""Cost per particle-step of the compression drivers of inputs/in.compress on one dense state:
growing the particles (fix grow, -var drive grow), shrinking the box (fix deform trate,
-var drive box), the pressure servo (fix deform/pressure, -var drive stress) and no driver at
all, measured side by side in one run.

    python bench/drivers_cost.py [--steps 3000] [--repeats 3] [--out FILE]

The state: the box path's 1728 spheres (Table 2, mu = 0.01, mu_r = 0.1) at nu = 0.6, the
restart file the deck writes there (made first, by inputs/run_compress.sh).  Every variant reads
it, keeps the run's pair style, damping and time step, adds its driver and runs the same steps;
the variants are alternated and repeated, the table gives the median loop time per
particle-step and its ratio to no driver.  A benchmark, not a test: nothing asserts on time.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from luding_analysis.io import machine
from luding_analysis.jobs.launch import child_env, run_deck

ROOT = Path(__file__).resolve().parents[1]
DT = 3e-5   # about t_c/27 of the final size: what dt/contact 25 uses there

DRIVERS = {
    "none": "",
    "grow (fix grow 0.2)": "fix drive all grow 0.2 numax 0.75",
    "box (fix deform trate -0.2)": "fix drive all deform 1 x trate -0.2 y trate -0.2 z trate -0.2 remap x",
    "stress (fix deform/pressure servo)": "fix drive all deform/pressure 1 x pressure 500 1 y pressure 500 1 "
                                          "z pressure 500 1 couple xyz normalize/pressure yes max/rate 0.2 remap x",
    # (deform/pressure every N > 1 steps would need the virial less often, but LAMMPS 4 Feb 2025
    # asks for it on the step after each change, not N steps on: "Virial was not tallied")
}


def deck(restart: Path, driver: str, steps: int) -> str:
    return f"""
read_restart {restart}
comm_modify  vel yes
neighbor     2e-4 bin
neigh_modify delay 0 every 1 check yes
timestep     {DT}
pair_style   luding spring_update before
fix          nve all nve/sphere
fix          damp all viscous 2e-5
{driver}
thermo       1000
run          {steps}
"""


def dense_state(work: Path) -> Path:
    out = work / "state"
    cmd = ["bash", str(ROOT / "inputs" / "run_compress.sh"), str(out), "-var", "drive", "box", "-var", "mu", "0.01",
           "-var", "mur", "0.1", "-var", "dtF", "25", "-var", "spring", "before", "-var", "dumpnu", "0.6",
           "-var", "stopnu", "0.6005", "-var", "rsteps", "0"]
    subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL, env=child_env())
    return out / "restart.load_nu0.600"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--out", type=Path)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        restart = dense_state(work)
        times: dict[str, list[float]] = {name: [] for name in DRIVERS}
        for _ in range(args.repeats):
            for name, driver in DRIVERS.items():
                d = work / name.split()[0]
                d.mkdir(exist_ok=True)
                _, log = run_deck(deck(restart, driver, args.steps), d)
                times[name].append(log.loop_seconds / (1728 * args.steps) * 1e9)
    base = statistics.median(times["none"])
    command = "python bench/drivers_cost.py" + (f" --steps {args.steps}" if args.steps != 3000 else "")
    lines = [f"# Cost of the compression drivers ({machine.describe()}, 1 rank)", "",
             f"`{command}`: 1728 spheres at nu = 0.6 (the box path's state, Table 2, mu = 0.01), {args.steps} steps "
             f"at dt = {DT:g}, {args.repeats} alternated repeats; median (min-max) ns per particle-step.", "",
             "| driver | ns per particle-step | ratio to none | ratio to grow |", "|---|---:|---:|---:|"]
    grow = statistics.median(times["grow (fix grow 0.2)"])
    for name, t in times.items():
        lines.append(f"| {name} | {statistics.median(t):.1f} ({min(t):.1f}-{max(t):.1f}) | "
                     f"{statistics.median(t) / base:.3f} | {statistics.median(t) / grow:.3f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
