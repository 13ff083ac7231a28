#!/usr/bin/env python3
"""Reads channels.h5 of `sidcar run --format hdf5` back with h5py (Debian
python3-h5py) and checks it (tests/cli/hdf5.sh runs it):

  hdf5_check.py compare CSV_DIR H5_DIR   the same run in both formats:
      every CSV column is one dataset (its `column` attribute the header's
      name, its `units` the header's brackets), and nothing else is; every
      value equals the CSV's within the CSV's rounding ("%.9g": relative
      5e-9); exact: the time (the run adds dt each step, from t = 0), and
      the root's statistics of each column (channel_static, _peak, _max,
      _min and their times, _rms: computed in C on the doubles written)
      against the values read back; the root's other attributes are
      summary.json's.
  hdf5_check.py complete H5_DIR STATUS [PLANNED]   a closed, valid file:
      its status, `rows` attribute = the length of every dataset >= 1, all
      finite, the time rising row after row (no row past the run's);
      summary.json says the same. PLANNED: every dataset was made for the
      whole run's PLANNED rows (its maximum length) and cut to the rows
      recorded.
  hdf5_check.py names H5_DIR NAME,...    the datasets are exactly these
      columns and t[s].
"""
import csv
import json
import math
import sys

import h5py
import numpy as np

# "%.9g" rounds to 9 significant digits: |printed - exact| <= 5e-9 |exact|
# (half a unit of the 9th digit, over the smallest value with that leading
# digit), and parsing it back adds at most one rounding of a double.
CSV_REL = 5e-9 + 2.3e-16


def datasets(f):
    """column name -> dataset, over the whole file."""
    out = {}

    def visit(_, obj):
        if isinstance(obj, h5py.Dataset):
            out[obj.attrs["column"]] = obj
    f.visititems(visit)
    return out


def unit_of(name):
    return name[name.rindex("[") + 1:-1]


def sequential_rms(v):
    s = 0.0
    for x in v:  # the C loop's order: sumsq += v * v, row after row
        s += x * x
    return math.sqrt(s / len(v))


def check_stats(name, v, t, a):
    i_max = int(np.argmax(v))  # the first of equal maxima, as the C's '>'
    i_min = int(np.argmin(v))
    want = {"static": v[0], "peak": float(np.max(np.abs(v))),
            "max": v[i_max], "max_t": t[i_max], "min": v[i_min],
            "min_t": t[i_min], "rms": sequential_rms(v)}
    for k, w in want.items():
        assert a[k] == w, f"{name}: channel_{k} = {a[k]!r}, read back {w!r}"


def compare(csv_dir, h5_dir):
    rows = list(csv.reader(open(csv_dir + "/channels.csv")))
    header, body = rows[0], rows[1:]
    summary = json.load(open(h5_dir + "/summary.json"))
    with h5py.File(h5_dir + "/channels.h5", "r") as f:
        ds = datasets(f)
        assert sorted(ds) == sorted(header), \
            f"columns differ: {sorted(set(ds) ^ set(header))[:5]}"
        assert f["time"].attrs["column"] == "t[s]"
        t = f["time"][()]
        n = len(body)
        assert len(t) == n == f.attrs["rows"] == summary["rows"], \
            (len(t), n, f.attrs["rows"], summary["rows"])
        # The time: dt added once a step from 0, a row every record_every.
        dt, every = f.attrs["dt_s"], int(f.attrs["record_every"])
        want, s = [], 0.0
        for k in range(n):
            want.append(s)
            for _ in range(every):
                s += dt
        assert list(t) == want, "the time is not the run's sum of dt"
        assert list(f.attrs["channels"]) == header[1:]
        keys = ("static", "peak", "rms", "max", "max_t", "min", "min_t")
        stats = {k: f.attrs["channel_" + k] for k in keys}
        worst = 0.0
        for c, name in enumerate(header):
            d = ds[name]
            assert d.dtype == np.dtype("<f8"), (name, d.dtype)
            assert d.attrs["units"] == unit_of(name), (name, d.attrs["units"])
            assert len(d.attrs["description"]) > 0, name
            v = d[()]
            printed = np.array([float(r[c]) for r in body])
            err = np.abs(printed - v)
            bound = CSV_REL * np.abs(v)
            bad = np.nonzero(err > bound)[0]
            assert len(bad) == 0, (f"{name} row {bad[0]}: h5 {v[bad[0]]!r}, "
                                   f"csv {body[bad[0]][c]}")
            nz = np.abs(v) > 0
            if nz.any():
                worst = max(worst, float(np.max(err[nz] / np.abs(v[nz]))))
            if c > 0:
                a = {k: stats[k][c - 1] for k in keys}
                check_stats(name, v, t, a)
                js = summary["channels"][name]
                for k in keys:
                    assert abs(js[k] - a[k]) <= CSV_REL * abs(a[k]), \
                        (name, k, js[k], a[k])
        # The root's attributes: summary.json's (but `measured`).
        for k in ("status", "dt_s", "duration_s", "record_every", "steps",
                  "rows"):
            assert f.attrs[k] == summary[k], (k, f.attrs[k], summary[k])
        assert f.attrs["model_file"] == summary["model_file"]["path"]
        assert f.attrs["model_file_fnv1a64"] == \
            summary["model_file"]["fnv1a64"]
        assert list(f.attrs["options"]) == summary["options"]
        assert f.attrs["tool_version"] == summary["tool"]["version"]
        assert bool(f.attrs["settle_done"]) == summary["settle"]["done"]
    print(f"{len(header)} columns x {n} rows: equal to the CSV within "
          f"{worst:.2g} relative (bound {CSV_REL:.3g}); time and summary "
          "attributes exact")


def complete(h5_dir, status, planned=None):
    summary = json.load(open(h5_dir + "/summary.json"))
    with h5py.File(h5_dir + "/channels.h5", "r") as f:
        n = int(f.attrs["rows"])
        assert f.attrs["status"] == status == summary["status"], \
            (f.attrs["status"], status, summary["status"])
        assert n >= 1 and n == summary["rows"], (n, summary["rows"])
        t = f["time"][()]
        assert np.all(np.diff(t) > 0), "the time does not rise every row"
        # (the root's exact double, not summary.json's 9 digits)
        assert t[-1] <= f.attrs["simulated_time_s"], \
            (t[-1], f.attrs["simulated_time_s"])
        for name, d in datasets(f).items():
            v = d[()]
            assert len(v) == n, (name, len(v), n)
            assert np.all(np.isfinite(v)), name
            if planned is not None:
                assert d.maxshape == (int(planned),), (name, d.maxshape)
    cut = f", cut from {planned} planned" if planned is not None else ""
    print(f"complete: status {status}, {n} rows{cut}")


def names(h5_dir, wanted):
    with h5py.File(h5_dir + "/channels.h5", "r") as f:
        got = sorted(datasets(f))
    want = sorted(wanted.split(",") + ["t[s]"])
    assert got == want, (got, want)
    print("datasets:", ", ".join(got))


if __name__ == "__main__":
    mode, args = sys.argv[1], sys.argv[2:]
    {"compare": compare, "complete": complete, "names": names}[mode](*args)
