"""A large scenario table costs at most 4x the file in peak memory (issue
15): a 25 MB table (about 700 000 points of the dyno input) loaded by
`sidcar run vehicles/powertrain.urdf`; the peak resident size of that run
minus that of the same run without a scenario, over the file's size.
libyaml's document loader took 26x; the reader builds its own compact tree
from the events (src/sim/scenario.c). Not run under the sanitizers (their
shadow memory is not the reader's).

usage: memory.py SIDCAR_EXE SOURCE_DIR WORKDIR
"""
import os, random, resource, shutil, subprocess, sys

exe, src, work = sys.argv[1:4]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
path = os.path.join(work, "big.yaml")
rng = random.Random(7)
with open(path, "w") as f:
    f.write("duration: 0.001\ndt: 1.0e-4\ninputs:\n  dyno:\n")
    t = 0.0
    while f.tell() < 25_000_000:
        f.write(f"    - [{t:.9f}, {rng.uniform(0, 20):.9f}]\n")
        t += 1e-6
size = os.path.getsize(path)
model = os.path.join(src, "vehicles", "powertrain.urdf")


def peak_kib(args):
    """Peak resident size [KiB] of one child run (getrusage of a fresh
    grandchild: the python wrapper's own is not counted)."""
    code = ("import resource, subprocess, sys; "
            "r = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL); "
            "print(r.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)")
    out = subprocess.run([sys.executable, "-c", code] + args,
                         capture_output=True, text=True, check=True).stdout
    rc, kib = out.split()
    assert rc == "0", f"exit {rc}: {args}"
    return int(kib)


common = [exe, "run", model, "--duration", "0.001", "--quiet"]
base = peak_kib(common + ["--output", os.path.join(work, "base")])
big = peak_kib(common + ["--scenario", path, "--output", os.path.join(work, "big")])
growth = (big - base) * 1024.0 / size
print(f"{size / 1e6:.1f} MB table: peak {big / 1024:.0f} MiB, without it "
      f"{base / 1024:.0f} MiB: growth {growth:.2f}x the file (limit 4x)")
if growth > 4.0:
    print("FAIL memory growth over 4x the file's size")
    sys.exit(1)
print("ok   memory growth within 4x the file's size")
