"""SID in free multi-DOF motion (issue 12, acceptance 3 and 6), on the
vehicles' own files and laws (docs/sid.md, "The tracking law").

1. vehicles/mount_rig.urdf (the block on its three mounts) shaken at 2,
   6.32, 20 and 40 Hz, 0.2 mm ramped over 1 s, 8 s: for every mount
   channel whose first-harmonic amplitude at the drive is at least 10 % of
   the largest of its kind (translations, rotations) at that frequency,
   the loop energy of its damping force per cycle over pi X1^2 (X1 the
   first harmonic) is the channel's k tg(phi) [a hysteretic element's
   loop, pi k tg X^2, at every frequency]: equal within 3 % across the four
   frequencies and within 2 % between the 1 s windows from 3 s. The same
   with the roll mode (the block's largest ry share in `sidcar modes`)
   excited by a torque about the crank axis at its frequency, no shaker.
   Every channel stays on its linear part (spring force / deflection the
   channel's k within 1e-6): the stops would add their own loops.
2. vehicles/powertrain.urdf idling (engine_start.yaml run to 14 s): the
   per-second RMS of each mount force channel, mean removed, varies by
   under 2 % over 10 s of idle (4-14 s: the start's transients, the
   slowest mode's at exp(-pi tg f t) with f about 5 Hz, are below 1e-3 of
   the firing response after 3 s of idle).

Usage: free_motion_sid.py SIDCAR SOURCE_DIR WORK_DIR
"""
import csv
import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

SIDCAR, SRC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
RIG = os.path.join(SRC, "vehicles", "mount_rig.urdf")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(args, out):
    os.makedirs(out, exist_ok=True)
    subprocess.run([SIDCAR, "run"] + args + ["--output", out, "--quiet"],
                   check=True, stdout=subprocess.DEVNULL)
    rows = list(csv.reader(open(os.path.join(out, "channels.csv"))))
    head = rows[0]
    return head, [[float(v) for v in r] for r in rows[1:]]


def rig_channels():
    """{bushing.axis: k} of the rig's mounts, from the file."""
    k = {}
    for b in ET.parse(RIG).getroot().iter():
        if not b.tag.endswith("bushing"):
            continue
        for ch in b:
            if ch.tag.endswith("channel"):
                for axis in ch.get("axis").split():
                    k[b.get("name") + "." + axis] = float(ch.get("k"))
    return k


def loops(head, data, f_hz, t_from=3.0):
    """{channel: [(E / (pi X1^2), X1) per window of whole cycles ~1 s]}."""
    col = {h: i for i, h in enumerate(head)}
    t = [r[0] for r in data]
    w = 2 * math.pi * f_hz
    ncyc = max(1, round(f_hz))
    win = ncyc / f_hz
    out = {}
    for h in head:
        name = h[:h.index("[")] if "[" in h else h
        if not (h.endswith("[m]") or h.endswith("[rad]")):
            continue
        damp = [c for c in head if c.startswith(name + "_damping")]
        if not damp:
            continue
        ix, idm = col[h], col[damp[0]]
        vals, t0 = [], t_from
        while t0 + win <= t[-1] + 1e-9:
            i0 = next(i for i, tt in enumerate(t) if tt >= t0 - 1e-12)
            i1 = next((i for i, tt in enumerate(t) if tt >= t0 + win - 1e-12),
                      len(t) - 1)
            e = sum(0.5 * (data[i][idm] + data[i - 1][idm]) *
                    (data[i][ix] - data[i - 1][ix]) for i in range(i0 + 1, i1 + 1))
            c = sum(data[i][ix] * math.cos(w * t[i]) for i in range(i0, i1))
            s = sum(data[i][ix] * math.sin(w * t[i]) for i in range(i0, i1))
            x1 = 2 * math.hypot(c, s) / (i1 - i0)
            vals.append((e / ncyc / (math.pi * x1 * x1), x1))
            t0 += win
        out[name] = vals
    return out


def linear_check(head, data, kch):
    """Largest |spring - k x| / max |k x| over the mount channels."""
    col = {h: i for i, h in enumerate(head)}
    worst = 0.0
    for name, k in kch.items():
        hx = [h for h in head if h.startswith(name + "[")]
        hs = [h for h in head if h.startswith(name + "_spring")]
        if not hx or not hs:
            continue
        xs = [r[col[hx[0]]] for r in data]
        fs = [r[col[hs[0]]] for r in data]
        top = max(abs(k * x) for x in xs)
        if top > 0:
            worst = max(worst, max(abs(f - k * x) for f, x in zip(fs, xs)) / top)
    return worst


kch = rig_channels()
# The shaker channels also need each channel's loss: k tg per channel.
loss = {}
for b in ET.parse(RIG).getroot().iter():
    if b.tag.endswith("bushing"):
        for ch in b:
            if ch.tag.endswith("channel"):
                for axis in ch.get("axis").split():
                    loss[b.get("name") + "." + axis] = float(ch.get("loss"))

by_freq = {}
for f in (2.0, 6.32, 20.0, 40.0):
    head, data = run([RIG, "--shake-freq", str(f), "--shake-amp", "2e-4",
                      "--shake-ramp", "1", "--duration", "8",
                      "--record-every", "2", "--channels", "mount_*"],
                     os.path.join(WORK, "shake_%g" % f))
    check(linear_check(head, data, kch) <= 1e-6,
          "shaken at %g Hz: every mount on its linear part" % f)
    by_freq[f] = loops(head, data, f)

# The roll mode: its frequency from `sidcar modes`.
modes_dir = os.path.join(WORK, "modes")
subprocess.run([SIDCAR, "modes", RIG, "--output", modes_dir], check=True,
               stdout=subprocess.DEVNULL)
mj = json.load(open(os.path.join(modes_dir, "modes.json")))
roll = max(mj["modes"], key=lambda m: m["ked"][4])  # x y z rx ry rz
f_roll = roll["f_undamped_hz"]
head, data = run([RIG, "--torque-link", "block", "--torque-amp", "15",
                  "--torque-freq", repr(f_roll), "--duration", "8",
                  "--record-every", "2", "--channels", "mount_*"],
                 os.path.join(WORK, "roll"))
check(linear_check(head, data, kch) <= 1e-6,
      "roll at %.4f Hz: every mount on its linear part" % f_roll)
roll_loops = loops(head, data, f_roll)


def big(res, name):
    rot = name.split(".")[-1].startswith("r")
    top = max(max(v[1] for v in vals) for n, vals in res.items()
              if n.split(".")[-1].startswith("r") == rot)
    return max(v[1] for v in res[name]) >= 0.1 * top


for name in sorted(kch):
    ref = kch[name] * loss[name]
    means = {}
    for f, res in list(by_freq.items()) + [("roll", roll_loops)]:
        if name not in res or not big(res, name):
            continue
        r = [v[0] for v in res[name]]
        m = sum(r) / len(r)
        means[f] = m
        check((max(r) - min(r)) / m <= 0.02,
              "%s at %s Hz: windows %.5g .. %.5g (within 2 %%)" %
              (name, f if f != "roll" else "roll %.4f" % f_roll, min(r), max(r)))
    if means:
        lo, hi = min(means.values()), max(means.values())
        check(hi / lo - 1 <= 0.03,
              "%s: loop energy / (pi X1^2) %.5g .. %.5g across %s (within "
              "3 %%; k tg = %.5g)" % (name, lo, hi,
                                     ", ".join(str(f) for f in means), ref))
        check(abs(hi / ref - 1) <= 0.03 and abs(lo / ref - 1) <= 0.03,
              "%s: the channel's k tg within 3 %%" % name)

# 2. Idle on the mounts.
head, data = run([os.path.join(SRC, "vehicles", "powertrain.urdf"),
                  "--scenario", os.path.join(SRC, "vehicles", "engine_start.yaml"),
                  "--duration", "14", "--record-every", "2",
                  "--channels", "mount_*_force*"], os.path.join(WORK, "idle"))
for j, h in enumerate(head):
    if not (h.startswith("mount_") and "_force" in h):
        continue
    rms = []
    for sec in range(4, 14):
        xs = [r[j] for r in data if sec <= r[0] < sec + 1]
        m = sum(xs) / len(xs)
        rms.append(math.sqrt(sum((x - m) ** 2 for x in xs) / len(xs)))
    check(max(rms) / min(rms) - 1 <= 0.02,
          "idle %s: per-second RMS %.5g .. %.5g (within 2 %%)" %
          (h, min(rms), max(rms)))

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")
