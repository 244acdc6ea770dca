#!/usr/bin/python3
"""sector_scaling.py: the sector mode's 2-thread speed-up on one drum, for
several schedules, OpenMP settings and K, on a machine shared with others.

    bench/sector_scaling.py [--ny NY] [--steps N] [--alternations N]
        [--repeat N] [--ks 8,16] [--modes lib,merged]
        [--waits unset,active,passive] [--binds unset,true]
        [--build DIR] [--max-other F]

Each measurement is one run of `sector_sched NY K 1:2 STEPS ALTERNATIONS
MODE` (bench/sector_sched.c, built by bench/sector-sched.sh): one drum,
warmed up 50 steps, then STEPS steps on 1 thread and STEPS on 2,
ALTERNATIONS times (default 10 and 40: about 60 ms a turn on 10 x 1024), so
that a slow spell of the machine, which on this virtual machine also comes
from the host and lasts seconds, hits both thread counts alike. A
measurement is kept only if the other processes on the machine used less
than F (default 0.05) of one processor during it (/proc/stat's busy time
less the run's own CPU time); before each try the script waits for 5 s in
which that holds. Per cell it prints the medians over REPEAT (default 3)
kept measurements of: ns per attempt on 1 and on 2 threads (sums over the
alternations), their ratio, and the median over the alternations of the
per-turn ratio, and how many tries were thrown away.

With OMP_WAIT_POLICY=active the idle OpenMP thread spins on the other
processor during the 1-thread turns.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def busy_seconds():
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:9]]
    return (v[0] + v[1] + v[2] + v[5] + v[6] + v[7]) / os.sysconf("SC_CLK_TCK")


def others(seconds):
    b0, w0 = busy_seconds(), time.monotonic()
    time.sleep(seconds)
    return (busy_seconds() - b0) / (time.monotonic() - w0)


def run_once(cmd, env):
    b0, w0 = busy_seconds(), time.monotonic()
    r0 = os.times()
    out = subprocess.run(cmd, env=env, capture_output=True, text=True,
                         check=True).stdout
    r1 = os.times()
    b1, w1 = busy_seconds(), time.monotonic()
    own = (r1.children_user - r0.children_user) + \
        (r1.children_system - r0.children_system)
    return out, (b1 - b0 - own) / (w1 - w0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ny", type=int, default=1024)
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--alternations", type=int, default=40)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--ks", default="8")
    ap.add_argument("--modes", default="lib")
    ap.add_argument("--waits", default="unset,active,passive")
    ap.add_argument("--binds", default="unset")
    ap.add_argument("--build", default=os.path.join(ROOT, "build-speed"))
    ap.add_argument("--max-other", type=float, default=0.05)
    a = ap.parse_args()
    prog = subprocess.run([os.path.join(HERE, "sector-sched.sh"), a.build],
                          capture_output=True, text=True,
                          check=True).stdout.strip()
    print(f"drum 10 x {a.ny} x 40 (default reading), turns of {a.steps} "
          f"steps, {a.alternations} alternations a measurement, kept when "
          f"others used < {a.max_other} of a CPU; medians of {a.repeat}")
    print(f"{'mode':<8} {'wait':<8} {'bind':<7} {'K':>4}  {'ns/att 1t':>9} "
          f"{'ns/att 2t':>9}  {'ratio':>6} {'range':>13}  {'per-turn':>8}  "
          f"thrown")
    sys.stdout.flush()
    for k in a.ks.split(","):
        for mode in a.modes.split(","):
            for wait in a.waits.split(","):
                for bind in a.binds.split(","):
                    env = {x: y for x, y in os.environ.items()
                           if x not in ("OMP_WAIT_POLICY", "OMP_PROC_BIND")}
                    if wait != "unset":
                        env["OMP_WAIT_POLICY"] = wait
                    if bind != "unset":
                        env["OMP_PROC_BIND"] = bind
                    cmd = [prog, str(a.ny), k, "1:2", str(a.steps),
                           str(a.alternations), mode]
                    t1, t2, ratio, turn, thrown = [], [], [], [], 0
                    while len(ratio) < a.repeat and thrown < 10 * a.repeat:
                        while others(5) >= a.max_other:
                            pass
                        out, other = run_once(cmd, env)
                        if other >= a.max_other:
                            thrown += 1
                            continue
                        m = re.search(r"1 thread ([0-9.]+) ns/att, 2 threads "
                                      r"([0-9.]+) ns/att, ratio of sums "
                                      r"([0-9.]+) \(per alternation: median "
                                      r"([0-9.]+)", out)
                        t1.append(float(m.group(1)))
                        t2.append(float(m.group(2)))
                        ratio.append(float(m.group(3)))
                        turn.append(float(m.group(4)))
                    if not ratio:
                        print(f"{mode:<8} {wait:<8} {bind:<7} {k:>4}  "
                              f"(no quiet run)")
                        continue
                    med = statistics.median
                    print(f"{mode:<8} {wait:<8} {bind:<7} {k:>4}  "
                          f"{med(t1):9.2f} {med(t2):9.2f}  {med(ratio):6.3f} "
                          f"{min(ratio):6.3f}-{max(ratio):.3f}  "
                          f"{med(turn):8.3f}  {thrown}")
                    sys.stdout.flush()


if __name__ == "__main__":
    main()
