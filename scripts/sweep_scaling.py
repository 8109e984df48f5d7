#!/usr/bin/env python3
"""The design sweep of Section 7 on a local Ray cluster of 1 and of 2 workers, each in its own
process: the time of each, the speed-up, and whether both optima equal the single-process
run's (`hybrid optimize` in this process) bit for bit.

    python3 -m venv /tmp/sweep && /tmp/sweep/bin/pip install ./python ray
    /tmp/sweep/bin/python scripts/sweep_scaling.py [PARAM_STEPS MOTION_STEPS]

The default grid (21 values per parameter, 30 per active) is about 5e8 evaluations of w_m,
some 20 s on one core.
"""
import json
import subprocess
import sys
import time

import dh_kinematics as dk

RUN = """
import json, sys, time, ray, dh_kinematics as dk
ray.init(num_cpus=int(sys.argv[1]), include_dashboard=False, log_to_driver=False)
t = time.perf_counter()
best = dk.optimize(param_steps=int(sys.argv[2]), motion_steps=int(sys.argv[3]), engine="ray",
                   shards=4 * int(sys.argv[1]), progress=False)
print(json.dumps({"seconds": time.perf_counter() - t, "best": best}))
"""


def main():
    steps = sys.argv[1:3] if len(sys.argv) >= 3 else ["21", "30"]
    single = dk.optimize(param_steps=int(steps[0]), motion_steps=int(steps[1]))
    runs = {}
    for workers in (1, 2):
        out = subprocess.run([sys.executable, "-c", RUN, str(workers), *steps],
                             capture_output=True, text=True, check=True)
        runs[workers] = json.loads(out.stdout.strip().splitlines()[-1])
        same = runs[workers]["best"] == single
        print(f"{workers} worker(s): {runs[workers]['seconds']:.1f} s, optimum equal to the "
              f"single-process run: {same}")
    print(f"speed-up on 2 workers: {runs[1]['seconds'] / runs[2]['seconds']:.2f}x")
    print(f"optimum: {single}")


if __name__ == "__main__":
    main()
