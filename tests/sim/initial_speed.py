#!/usr/bin/env python3
"""A scenario's initial vehicle speed (`initial_speed:`, `--initial-speed`,
sc_sim_roll) on vehicles/global_car.urdf: the car starts rolling at t = 0,
wheels without slip, the driveline turning through the differential and
the engaged gear up to the crank.

Two runs (each one settle, about 5 s):
  1 on a 5 % descent in 2nd gear, clutch engaged, held on the brakes while
    it settles and released after the first step, initial_speed 12.5 m/s
    (no round number: nothing matches by accident). At t = 0 (the row
    before any step):
      - vehicle.speed = V within 1e-3: the speed channel is the body's x
        axis component, and the body pitches on its suspension by well
        under a degree (cos 1 deg = 1 - 1.5e-4);
      - each tire's wheel speed = V / rho, rho = R - Fz / kz the loaded
        radius of the settled load (kz delta = Fz at rest, the tire law of
        docs/tire.md), within 1e-3: the wheel's toe and camber (a few
        mrad) tilt its rolling direction off the car's x axis by their
        cosine, 1e-5, and the speed channel's pitch above;
      - the differential's carrier turns at the mean of its side gears and
        the crank at the carrier's rate times the gear chain (2nd gear and
        final drive, read from the URDF), the clutch without slip: the
        constraints are solved to rounding, so 1e-6 (the CSV's 9 digits);
      - the car moves along the road: over the first step the body's
        centre of mass moves at rise/run = the grade and at V, within
        1e-3 (one step's acceleration, a few m/s^2 x 1e-4 s, is 1e-4 of V).
  2 on the flat in neutral, clutch engaged, initial_speed 8 m/s: the
    wheels and the differential roll as before, the gearbox input and the
    crank (joined by the engaged clutch) stay at rest on their housing,
    within rounding.
Then bad input: --initial-speed beyond 100 m/s, and on a model without a
vehicle (exit 2, the option named, nothing written).
Usage: initial_speed.py SIDCAR SOURCE_DIR WORKDIR
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

NS = "{https://sidcar.dev/urdf}"
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def close(got, want, rel, what):
    err = abs(got - want) / max(abs(want), 1e-300)
    check(err <= rel, "%s: %.9g against %.9g (%.2e, limit %.0e)"
          % (what, got, want, err, rel))


def model_facts(urdf):
    """The gear chain of 2nd gear and the tires' radius and kz."""
    root = ET.parse(urdf).getroot()
    gears = root.findall(NS + "gear")
    second = [g for g in gears if g.get("select") == "2"]
    assert len(second) == 1, "one 2nd-gear mesh expected"
    out_joint = second[0].get("joint2")
    final = [g for g in gears if g.get("joint1") == out_joint and
             not g.get("select")]
    assert len(final) == 1, "one final drive on the gearbox output expected"
    chain = abs(float(second[0].get("ratio"))) * abs(float(final[0].get("ratio")))
    tires = {t.get("name"): (float(t.get("radius")), float(t.get("kz")))
             for t in root.findall(NS + "tire")}
    return chain, final[0].get("joint2"), tires


def scenario(work, name, what, head, gear, dt):
    """A scenario file: held on the brakes while it settles (parked),
    released after the first step; in `gear` from the start."""
    path = os.path.join(work, name + ".yaml")
    with open(path, "w") as f:
        f.write("# %s\n%sdt: %g\nduration: 0.002\ninputs:\n"
                "  gear: {interp: step, points: [[0, %d]]}\n"
                "  brake: {interp: step, points: [[0, 1], [%g, 0]]}\n"
                % (what, head, dt, gear, dt))
    return path


def run(exe, args, out):
    shutil.rmtree(out, ignore_errors=True)
    p = subprocess.run([exe, "run"] + args + ["--output", out, "--quiet"],
                       capture_output=True, text=True, timeout=600)
    return p


def rows(out):
    with open(os.path.join(out, "channels.csv")) as f:
        r = list(csv.reader(f))
    head = r[0]
    return [{head[i]: float(v) for i, v in enumerate(row)} for row in r[1:]]


def rolling_checks(r0, v, tires, chain, carrier, in_gear, label):
    close(r0["vehicle.speed[m/s]"], v, 1e-3, label + ": vehicle speed at t = 0")
    for name, (radius, kz) in sorted(tires.items()):
        rho = radius - r0[name + ".load[N]"] / kz
        close(r0[name + ".wheel_speed[rad/s]"], v / rho, 1e-3,
              label + ": %s wheel speed = V / loaded radius" % name)
    sides = 0.5 * (r0["side_l.rate[rad/s]"] + r0["side_r.rate[rad/s]"])
    close(r0[carrier + ".rate[rad/s]"], sides, 1e-6,
          label + ": carrier at the side gears' mean")
    rpm = r0["engine.engine_speed[rpm]"]
    if in_gear:
        close(abs(rpm), abs(sides) / chain * 30 / math.pi, 1e-6,
              label + ": engine speed through 2nd gear and the final drive")
    else:
        check(abs(rpm) < 1e-6 and abs(r0["input_shaft.rate[rad/s]"]) < 1e-6,
              label + ": in neutral the crank and the gearbox input stay at "
              "rest (%.3g rpm, %.3g rad/s)" % (rpm, r0["input_shaft.rate[rad/s]"]))
    check(abs(r0["clutch.slip[rad/s]"]) < 1e-6,
          label + ": the clutch does not slip (%.3g rad/s)" % r0["clutch.slip[rad/s]"])


def main():
    exe, src, work = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(work, exist_ok=True)
    urdf = os.path.join(src, "vehicles", "global_car.urdf")
    chain, carrier, tires = model_facts(urdf)

    # 1: a 5 % descent, 2nd gear, 12.5 m/s.
    v, grade, dt = 12.5, -0.05, 1e-4
    scen = scenario(work, "roll_descent", "rolling at 12.5 m/s in 2nd down "
                    "a 5 % grade", "slope: %g\ninitial_speed: %g\n"
                    % (100 * grade, v), 2, dt)
    out = os.path.join(work, "roll_descent")
    p = run(exe, [urdf, "--scenario", scen, "--record-every", "1"], out)
    check(p.returncode == 0, "descent run: exit %d %s" % (p.returncode, p.stderr[-300:]))
    if p.returncode == 0:
        r = rows(out)
        rolling_checks(r[0], v, tires, chain, carrier, True, "descent, 2nd")
        dx = r[1]["body.com_x[m]"] - r[0]["body.com_x[m]"]
        dz = r[1]["body.com_z[m]"] - r[0]["body.com_z[m]"]
        close(dz / dx, grade, 1e-3, "descent: the body moves along the road")
        close(math.hypot(dx, dz) / dt, v, 1e-3, "descent: at the set speed")

    # 2: the flat in neutral, 8 m/s (from the command line).
    v = 8.0
    scen = scenario(work, "roll_neutral", "rolling in neutral on the flat",
                    "", 0, dt)
    out = os.path.join(work, "roll_neutral")
    p = run(exe, [urdf, "--scenario", scen, "--initial-speed", str(v),
                  "--record-every", "10"], out)
    check(p.returncode == 0, "neutral run: exit %d %s" % (p.returncode, p.stderr[-300:]))
    if p.returncode == 0:
        rolling_checks(rows(out)[0], v, tires, chain, carrier, False, "flat, neutral")

    # Bad input: exit 2, the option named, nothing written.
    powertrain = os.path.join(src, "vehicles", "powertrain.urdf")
    for args, frag in (
            ([urdf, "--initial-speed", "150"],
             "option --initial-speed must be within -100..100 m/s"),
            ([powertrain, "--initial-speed", "5"],
             "option --initial-speed: the model has no vehicle")):
        out = os.path.join(work, "roll_bad")
        p = run(exe, args + ["--duration", "0.01"], out)
        check(p.returncode == 2 and frag in p.stderr and not os.path.exists(out),
              "bad input %s: exit %d, '%s'" % (args[1:], p.returncode,
                                                p.stderr.strip()[:200]))
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
