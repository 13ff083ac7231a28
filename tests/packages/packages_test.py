#!/usr/bin/env python3
"""The package list is complete: every file the build and the tests use from
outside the tree belongs to a Debian package that tools/debian-packages.txt
lists or that a listed package pulls in (Depends/Pre-Depends, recursively:
tools/setup.sh installs without recommends), or to an Essential package
(on every Debian root).

The files: the shared libraries of every program in the build tree (ldd),
every header the compiler read (the build's .o.d dependency files), the
libraries on the link lines (CMakeFiles/*/link.txt: absolute paths and -l),
the .pc files of the pkg-config modules the build uses, the sanitizer and
fuzzer runtimes of gcc and clang (tests/urdf/fuzz.sh links clang's
libFuzzer and ASan), and the programs the build and the tests run. Each is
mapped with `dpkg -S`.

It fails when a listed package is removed. With a copy of the list without
libyaml-dev (the test packages_list_detects_removal does this on every run,
through --without libyaml-dev):

  $ grep -v libyaml-dev tools/debian-packages.txt > /tmp/list.txt
  $ python3 tests/packages/packages_test.py --list /tmp/list.txt \
      --build build --source . --shared ../shared --cc /usr/bin/cc \
      --cxx /usr/bin/c++ --make /usr/bin/gmake
  FAIL libyaml-0-2 (not in the list, not pulled in): /lib/x86_64-linux-gnu/libyaml-0.so.2 (shared library)
  FAIL libyaml-0-2, libyaml-dev (not in the list, not pulled in): /usr/lib/x86_64-linux-gnu/libyaml.so (linked)
  FAIL libyaml-dev (not in the list, not pulled in): /usr/include/yaml.h (header), /usr/lib/x86_64-linux-gnu/pkgconfig/yaml-0.1.pc (pkg-config yaml-0.1)
  13 listed packages pull in 288 (with the Essential ones); 444 files used from outside the tree: 440 passed, 3 failed

and without libclang-rt-14-dev (the gap of issue 16: clang only recommends
it), the same way:

  FAIL libclang-rt-14-dev (not in the list, not pulled in): /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.asan-x86_64.a (clang runtime), /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.asan_cxx-x86_64.a (clang runtime), /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a (clang runtime), and 2 more

(where it is not installed at all: "FAIL clang runtime
libclang_rt.fuzzer-x86_64.a is missing ..."). Programs are looked up in
/usr/sbin:/usr/bin:/sbin:/bin, not on PATH, so a python3 of pyenv does not
hide a missing python3.

usage: packages_test.py --list FILE --build DIR --source DIR --cc CC
       --cxx CXX --make MAKE [--without PKG]
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

PKG_MODULES = ["ode", "urdfdom", "tinyxml", "yaml-0.1", "osmesa", "libpng",
               "assimp", "libjpeg", "json-c", "lapacke", "hdf5"]
# Python modules the tests import from the system's python3
# (tests/cli/hdf5_check.py): each module's files are mapped like the rest.
PYTHON_MODULES = ["h5py", "numpy"]
# Programs the build and the tests run (tests/**/*.sh, CMakeLists.txt,
# src/cli/gnuplot.c, tools/test.sh).
PROGRAMS = ["bash", "sh", "python3", "gnuplot", "cmp", "diff", "awk", "sed",
            "grep", "od", "timeout", "mknod", "mktemp", "check_urdf", "ldd",
            "cmake", "ctest", "pkg-config", "clang", "clang++", "dpkg",
            "dpkg-query", "ar", "ld", "munged", "mungekey", "slurmctld",
            "slurmd", "sbatch", "squeue", "scontrol", "scancel", "sinfo"]
CLANG_RUNTIMES = ["libclang_rt.fuzzer-x86_64.a", "libclang_rt.asan-x86_64.a",
                  "libclang_rt.asan_cxx-x86_64.a",
                  "libclang_rt.ubsan_standalone-x86_64.a",
                  "libclang_rt.ubsan_standalone_cxx-x86_64.a"]
GCC_RUNTIMES = ["libasan.so", "libubsan.so", "libstdc++.so", "libm.so",
                "libgcc_s.so", "crt1.o"]


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def read_list(path, without):
    names = []
    with open(path) as f:
        for line in f:
            name = line.split("#", 1)[0].strip()
            if name and name != without:
                names.append(name)
    return names


def inside(path, roots):
    return any(path == r or path.startswith(r + os.sep) for r in roots)


def elf_programs(build):
    for dirpath, _, files in os.walk(build):
        for name in files:
            p = os.path.join(dirpath, name)
            if name.endswith((".o", ".a")) or not os.access(p, os.X_OK):
                continue
            try:
                with open(p, "rb") as f:
                    if f.read(4) == b"\x7fELF":
                        yield p
            except OSError:
                pass


def main():
    ap = argparse.ArgumentParser()
    for a in ("--list", "--build", "--source", "--cc", "--cxx", "--make"):
        ap.add_argument(a, required=True)
    ap.add_argument("--without", default=None)
    ap.add_argument("--shared", default=None)
    args = ap.parse_args()
    build = os.path.realpath(args.build)
    roots = [build, os.path.realpath(args.source)]
    if args.shared:
        roots.append(os.path.realpath(args.shared))
    problems = []
    used = {}  # path -> why

    def use(path, why):
        path = os.path.normpath(path)
        if not inside(os.path.realpath(path), roots):
            used.setdefault(path, why)

    # 1. shared libraries of every program built (ldd)
    progs = list(elf_programs(build))
    if not progs:
        problems.append("no programs in " + build + " (not built?)")
    for p in progs:
        r = run(["ldd", p])
        for line in r.stdout.splitlines():
            if "not found" in line:
                problems.append(f"{p}: {line.strip()}")
            m = re.search(r"(/\S+) \(0x", line)
            if m:
                use(m.group(1), "shared library")

    # 2. headers read by the compiler (.o.d files next to the objects)
    for dirpath, _, files in os.walk(build):
        for name in files:
            if not name.endswith(".o.d"):
                continue
            with open(os.path.join(dirpath, name), errors="replace") as f:
                text = f.read().replace("\\\n", " ")
            for tok in text.split():
                if tok.startswith("/") and not tok.endswith(":"):
                    use(tok, "header")

    # 3. link lines
    libs = set()
    for dirpath, _, files in os.walk(build):
        if "link.txt" not in files:
            continue
        with open(os.path.join(dirpath, "link.txt")) as f:
            for tok in f.read().split():
                if tok.startswith("/") and re.search(r"\.(so[.0-9]*|a)$", tok):
                    use(tok, "linked")
                elif tok.startswith("-l") and len(tok) > 2:
                    libs.add(tok[2:])
    for cc in (args.cc, args.cxx):
        for lib in sorted(libs) + [x[3:-3] for x in GCC_RUNTIMES if x.endswith(".so")]:
            for ext in (".so", ".a"):
                p = run([cc, "-print-file-name=lib" + lib + ext]).stdout.strip()
                if os.path.isabs(p) and os.path.exists(p):
                    use(p, "linked -l" + lib)
                    break
        p = run([cc, "-print-file-name=crt1.o"]).stdout.strip()
        if os.path.isabs(p):
            use(p, "C runtime")

    # 4. pkg-config modules and what they require
    seen, todo = set(), list(PKG_MODULES)
    while todo:
        m = todo.pop()
        if m in seen:
            continue
        seen.add(m)
        d = run(["pkg-config", "--variable=pcfiledir", m]).stdout.strip()
        if not d:
            problems.append(f"pkg-config module {m} not found")
            continue
        use(os.path.join(d, m + ".pc"), "pkg-config " + m)
        for line in run(["pkg-config", "--print-requires", m]).stdout.splitlines():
            if line.split():
                todo.append(line.split()[0])

    # 5. sanitizer and fuzzer runtimes (clang for tests/urdf/fuzz.sh)
    clang = shutil.which("clang")
    if not clang:
        problems.append("clang is not installed (tests/urdf/fuzz.sh needs it)")
    else:
        for rt in CLANG_RUNTIMES:
            p = run([clang, "-print-file-name=" + rt]).stdout.strip()
            if os.path.isabs(p) and os.path.exists(p):
                use(p, "clang runtime")
            else:
                problems.append(f"clang runtime {rt} is missing: the package "
                                "that brings it is not in the list "
                                "(Debian 12: libclang-rt-14-dev)")

    # 6. programs
    # (looked up in the system's folders: a python3 of pyenv or a cmake in
    # /usr/local on PATH first would hide a gap in the list)
    system_path = "/usr/sbin:/usr/bin:/sbin:/bin"
    for prog in PROGRAMS + [args.cc, args.cxx, args.make]:
        p = shutil.which(os.path.basename(prog), path=system_path) \
            if not os.path.isabs(prog) or inside(prog, ["/usr/local"]) else prog
        if p:
            use(p, "program " + os.path.basename(prog))
        else:
            problems.append(f"program {prog} is not installed in {system_path}")

    # 7. Python modules, as the system's python3 finds them
    py = shutil.which("python3", path=system_path)
    for mod in PYTHON_MODULES:
        r = run([py or "python3", "-c", f"import {mod}; print({mod}.__file__)"])
        if r.returncode == 0 and r.stdout.strip():
            use(r.stdout.strip(), "python module " + mod)
        else:
            problems.append(f"python3 module {mod} cannot be imported by "
                            f"{py}: the package that brings it is not "
                            "installed")

    # map every file to its package (dpkg -S, one call); usrmerge and
    # alternatives: also the real path and the /usr-less or /usr path.
    cands = {}
    for path in used:
        c = {path, os.path.realpath(path)}
        for q in list(c):
            if q.startswith("/usr/"):
                c.add(q[4:])
            elif re.match(r"/(bin|sbin|lib|lib64)/", q):
                c.add("/usr" + q)
        cands[path] = c
    allc = sorted(set().union(*cands.values())) if cands else []
    owner = {}
    for i in range(0, len(allc), 500):
        out = run(["dpkg", "-S"] + allc[i:i + 500]).stdout
        for line in out.splitlines():
            if line.startswith("diversion "):
                continue
            pkgs, _, path = line.partition(": ")
            if not path:
                continue
            owner.setdefault(path, set()).update(
                p.strip().split(":")[0] for p in pkgs.split(","))
    file_pkgs = {}
    for path, c in cands.items():
        pk = set().union(*(owner.get(q, set()) for q in c))
        if not pk:
            problems.append(f"{path} ({used[path]}) belongs to no Debian package")
        file_pkgs[path] = pk

    # what the list pulls in: installed packages' Depends and Pre-Depends
    fmt = "${Package}\t${db:Status-Abbrev}\t${Essential}\t${Provides}\t${Depends}, ${Pre-Depends}\n"
    installed, provides, deps, essential = set(), {}, {}, set()
    for line in run(["dpkg-query", "-W", "-f=" + fmt]).stdout.splitlines():
        f = line.split("\t")
        if len(f) != 5 or not f[1].startswith("ii"):
            continue
        name = f[0]
        installed.add(name)
        if f[2] == "yes":
            essential.add(name)
        for pv in f[3].split(","):
            if pv.strip():
                provides.setdefault(pv.split()[0].split(":")[0], set()).add(name)
        deps.setdefault(name, []).append(f[4])

    def resolve(alt):
        name = alt.split()[0].split(":")[0]
        if name in installed:
            return {name}
        return provides.get(name, set())

    listed = read_list(args.list, args.without)
    for p in listed:
        if p not in installed:
            problems.append(f"listed package {p} is not installed (run tools/setup.sh)")
    closure, todo = set(), [p for p in listed + sorted(essential) if p in installed]
    while todo:
        p = todo.pop()
        if p in closure:
            continue
        closure.add(p)
        for field in deps.get(p, []):
            for dep in field.split(","):
                if not dep.strip():
                    continue
                for alt in dep.split("|"):  # the first installed alternative
                    r = resolve(alt.strip())
                    if r:
                        todo.extend(r)
                        break

    missing = {}
    for path, pk in sorted(file_pkgs.items()):
        if pk and not pk & closure:
            missing.setdefault(", ".join(sorted(pk)), []).append(
                f"{path} ({used[path]})")
    passed = sum(1 for pk in file_pkgs.values() if pk & closure)
    for pkg, files in sorted(missing.items()):
        more = f", and {len(files) - 3} more" if len(files) > 3 else ""
        problems.append(f"{pkg} (not in the list, not pulled in): "
                        + ", ".join(files[:3]) + more)
    for p in problems:
        print("FAIL", p)
    print(f"{len(listed)} listed packages pull in {len(closure)} (with the "
          f"Essential ones); {len(used)} files used from outside the tree: "
          f"{passed} passed, {len(problems)} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
