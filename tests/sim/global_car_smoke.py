#!/usr/bin/env python3
"""A short smoke of vehicles/global_car.urdf: what stands in for the full
acceptance (global_car_test.py, minutes) where that is too slow, as under
the sanitizers (tools/test.sh).

Runs `sidcar run` on startup_flat for its first second (settle, starter
in at 0.1 s, fuel at 0.3 s, starter out at 0.8 s) and checks facts that a
broken build cannot meet by accident:
  1 exit 0; summary.json: status ok, 10000 steps, 1 s, 501 rows;
  2 channels.csv: t = 0, 0.002, ..., 1 (a row every 20 steps of 1e-4 s),
    every value finite;
  3 static equilibrium (row 0): the mounts' vertical forces carry the
    powertrain's weight and the tires' loads the car's, within what the
    settle leaves unbalanced (settle_bound);
  4 the engine runs on its own: after the starter is out its speed is
    the idle governor's, within 10%.
Usage: global_car_smoke.py SIDCAR SOURCE_DIR WORKDIR
"""
import json
import math
import os
import shutil
import subprocess
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import global_car_test as gc  # noqa: E402 (its checks and model helpers)

DT = 1e-4
DURATION = 1.0
# sc_sim_default_options (src/sim/sim.c): the settle ends when every body
# has moved slower than SETTLE_SPEED [m/s] for 0.1 s, under ODE's velocity
# damping of time constant SETTLE_TAU [s].
SETTLE_SPEED = 1e-6
SETTLE_TAU = 0.01


def settle_bound():
    """What the settle may leave unbalanced, relative to a weight: the
    velocity damping still holds up to m v / tau on a body of mass m that
    moves at v < SETTLE_SPEED, so m SETTLE_SPEED / SETTLE_TAU of its m g:
    1.0e-5 (measured: 7e-8 for the mounts, 1e-8 for the tires)."""
    return SETTLE_SPEED / (SETTLE_TAU * gc.G)


def main():
    exe, src, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = os.path.join(work, "startup_flat_1s")
    cmd = [exe, "run", os.path.join(src, "vehicles", "global_car.urdf"),
           "--scenario", os.path.join(src, "vehicles", "startup_flat.yaml"),
           "--duration", str(DURATION), "--record-every",
           str(gc.RECORD_EVERY), "--output", out]
    p = subprocess.run(cmd, capture_output=True, text=True)
    gc.check(p.returncode == 0, f"startup_flat for {DURATION:g} s runs "
             f"(exit {p.returncode}) " + p.stderr.strip()[-300:])
    if p.returncode != 0:
        return 1

    # 1: the summary.
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    steps = round(DURATION / DT)
    rows = steps // gc.RECORD_EVERY + 1
    gc.check(s["status"] == "ok" and s["steps"] == steps
             and s["simulated_time_s"] == DURATION and s["rows"] == rows,
             f"summary.json: status {s['status']}, {s['steps']} steps, "
             f"{s['simulated_time_s']} s, {s['rows']} rows (expected ok, "
             f"{steps}, {DURATION:g}, {rows})")

    # 2: the time column and finite values.
    r = gc.Run(os.path.join(out, "channels.csv"))
    step = gc.RECORD_EVERY * DT
    worst = max(abs(t - i * step) for i, t in enumerate(r.t))
    gc.check(len(r.t) == rows and worst < 1e-9,
             f"channels.csv: {len(r.t)} rows, t = 0 .. {r.t[-1]:g} s every "
             f"{step:g} s (worst {worst:.1e} s off)")
    gc.all_finite(r, "startup_flat 1 s")

    # 3: static equilibrium, as global_car_test's static_checks but within
    # the settle's own bound.
    tol = settle_bound()
    root, masses = gc.model_masses(
        os.path.join(src, "vehicles", "global_car.urdf"))
    m_pt = sum(gc.body_mass(masses, b) for b in gc.POWERTRAIN)
    fz = sum(r[f"{m}.force_world_z[N]"][0] for m in gc.MOUNTS)
    err = fz / (m_pt * gc.G) - 1
    gc.check(abs(err) < tol, f"static: mount vertical forces / (m_pt g) - 1 "
             f"= {err:+.2e} (m_pt = {m_pt:.1f} kg, within {tol:.1e})")
    total = sum(masses.values())
    loads = sum(r[f"tire_{c}.load[N]"][0] for c in ("fl", "fr", "rl", "rr"))
    err = loads / (total * gc.G) - 1
    gc.check(abs(err) < tol, f"static: tire loads / (M g) - 1 = {err:+.2e} "
             f"(M = {total:.1f} kg, within {tol:.1e})")

    # 4: the engine idles on its own once the starter is out (0.8 s).
    idle = float(gc.find(root, "engine", "engine").get("idle_speed")) \
        * 30 / math.pi
    i0 = r.index(0.85)
    starter = max(abs(v) for v in r["engine.starter_torque[N*m]"][i0:])
    speed = gc.mean(r["engine.engine_speed[rpm]"][i0:])
    gc.check(starter == 0 and abs(speed / idle - 1) < 0.10,
             f"engine: {speed:.0f} rpm over 0.85-1 s with the starter out "
             f"(torque {starter:g} N m), idle speed {idle:.0f} rpm "
             "(within 10%)")
    return 1 if gc.failures else 0


if __name__ == "__main__":
    sys.exit(main())
