"""Applies each mutation of mutations.yaml to a scratch copy of the checkout, builds the
targets it names, runs the ctest regex it names, and reports it caught (a test failed) or
survived (every test passed). A mutation whose text is not found exactly once, or that does
not compile, is an error of the table, not a catch. Exit status: 0 when every mutation was
caught, 1 otherwise."""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml


def sh(cmd, cwd, log, timeout):
    with open(log, "a") as f:
        f.write(f"\n$ {' '.join(cmd)}\n")
        f.flush()
        p = subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, timeout=timeout)
    return p.returncode


def copy_tree(root: Path, dst: Path):
    # The tracked files as they are in the working tree (uncommitted edits included).
    files = subprocess.run(["git", "ls-files", "-z"], cwd=root, check=True, stdout=subprocess.PIPE).stdout
    for rel in files.decode().split("\0"):
        if not rel:
            continue
        src = root / rel
        if not src.is_file():
            continue
        out = dst / rel
        out.parent.mkdir(parents=True, exist_ok=True)
        data = src.read_bytes()
        # Written only when different, and with a fresh mtime (not the original's): a kept
        # scratch build must rebuild what a mutation of an earlier run left behind.
        if not out.exists() or out.read_bytes() != data:
            out.write_bytes(data)
            shutil.copymode(src, out)


def failed_tests(log: Path, start: int) -> str:
    """The GoogleTest cases (or else the CTest tests) that failed, from the log past start."""
    with open(log, errors="replace") as f:
        f.seek(start)
        text = f.read()
    names = re.findall(r"\[  FAILED  \] ([A-Za-z0-9_]+\.[A-Za-z0-9_/]+)", text)
    if not names:
        names = re.findall(r"^\s*\d+ - (\S+) \(Failed\)", text, re.M)
    if not names:
        names = re.findall(r"^(FAIL|ERROR): (\S+)", text, re.M)
        names = [n[1] for n in names]
    return ", ".join(dict.fromkeys(names)) or "a failing test"


def load_table(path: Path):
    table = yaml.safe_load(path.read_text())
    ids = set()
    for m in table:
        for key in ("id", "what", "file", "original", "replacement", "targets", "tests"):  # + gtest_filter
            if key not in m:
                sys.exit(f"{path}: mutation {m.get('id', '?')} lacks '{key}'")
        if m["id"] in ids:
            sys.exit(f"{path}: mutation id {m['id']} twice")
        ids.add(m["id"])
    return table


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--only", default="", help="comma-separated mutation ids")
    ap.add_argument("--scratch", default="", help="scratch directory (default: a new one under /tmp)")
    ap.add_argument("--keep", action="store_true", help="keep the scratch directory")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    root = Path(a.root)
    table = load_table(root / "tests" / "mutation" / "mutations.yaml")
    if a.only:
        want = set(a.only.split(","))
        table = [m for m in table if m["id"] in want]
        if not table:
            sys.exit(f"no mutation with id in {sorted(want)}")

    scratch = Path(a.scratch) if a.scratch else Path(tempfile.mkdtemp(prefix="cohelm_mutate_"))
    # The build inside the copy, as in a checkout: with CCACHE_BASEDIR = the copy, the
    # compiler sees the same relative paths as in any checkout and ccache hits.
    src = scratch / "src"
    build = src / "build"
    # Copied over any earlier copy: a kept --scratch reuses its build tree.
    src.mkdir(parents=True, exist_ok=True)
    copy_tree(root, src)
    # The files the table mutates are rebuilt once in the baseline, whatever an interrupted
    # earlier run left in a kept build tree.
    for m in table:
        if (src / m["file"]).exists():
            (src / m["file"]).touch()
    log = scratch / "mutate.log"
    print(f"mutate: scratch copy in {src}, build in {build}, log {log}", flush=True)
    env_launcher = []
    if shutil.which("ccache"):
        os.environ.setdefault("CCACHE_BASEDIR", str(src))
        env_launcher = ["-DCMAKE_C_COMPILER_LAUNCHER=ccache", "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"]
    if not (build / "build.ninja").exists():
        rc = sh(["cmake", "-S", str(src), "-B", str(build), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release"] +
                env_launcher, scratch, log, 600)
        if rc != 0:
            sys.exit(f"mutate: cmake failed, see {log}")

    targets = sorted({t for m in table for t in m["targets"].split()})
    regexes = sorted({m["tests"] for m in table})
    # A mutant needs one failure, not all of them: stop a GoogleTest binary at the first.
    os.environ["GTEST_FAIL_FAST"] = "1"
    t0 = time.monotonic()
    # The unmutated copy must build and pass the same tests, or a "catch" means nothing.
    if sh(["ninja", "-C", str(build), f"-j{a.jobs}"] + targets, scratch, log, 3600) != 0:
        sys.exit(f"mutate: the unmutated copy does not build, see {log}")
    for rx in regexes:
        if sh(["ctest", "--test-dir", str(build), "-R", rx, "--output-on-failure", "--no-tests=error"], scratch, log,
              1800) != 0:
            sys.exit(f"mutate: the unmutated copy fails '{rx}', see {log}")
    print(f"mutate: baseline built and passing in {time.monotonic() - t0:.0f} s", flush=True)

    rows = []
    for m in table:
        f = src / m["file"]
        original = f.read_text()
        n = original.count(m["original"])
        t1 = time.monotonic()
        if n != 1:
            rows.append((m, f"ERROR: original text found {n} times", 0.0))
            print(f"mutate: {m['id']}: ERROR original text found {n} times in {m['file']}", flush=True)
            continue
        f.write_text(original.replace(m["original"], m["replacement"]))
        try:
            if sh(["ninja", "-C", str(build), f"-j{a.jobs}"] + m["targets"].split(), scratch, log, 3600) != 0:
                verdict = "ERROR: does not build"
            else:
                start = log.stat().st_size
                # Optional: only some GoogleTest cases, to show that one test alone catches it.
                if m.get("gtest_filter"):
                    os.environ["GTEST_FILTER"] = m["gtest_filter"]
                else:
                    os.environ.pop("GTEST_FILTER", None)
                rc = sh(["ctest", "--test-dir", str(build), "-R", m["tests"], "--output-on-failure", "--no-tests=error"],
                        scratch, log, 1800)
                verdict = f"caught by {failed_tests(log, start)}" if rc != 0 else "SURVIVED"
        finally:
            f.write_text(original)
        dt = time.monotonic() - t1
        rows.append((m, verdict, dt))
        print(f"mutate: {m['id']}: {verdict} ({dt:.0f} s)", flush=True)

    total = time.monotonic() - t0
    lines = ["| id | mutation | file | tests | result | s |", "|---|---|---|---|---|---|"]
    for m, verdict, dt in rows:
        tests = m["tests"] + (f" ({m['gtest_filter']})" if m.get("gtest_filter") else "")
        lines.append(f"| {m['id']} | {m['what']} | `{m['file']}` | `{tests}` | {verdict} | {dt:.0f} |")
    caught = sum(1 for _, v, _ in rows if v.startswith("caught"))
    lines.append(f"\n{caught} of {len(rows)} caught; {total:.0f} s in all (baseline included), -j{a.jobs}")
    report = "\n".join(lines)
    (scratch / "report.md").write_text(report + "\n")
    print(report)
    # Leave the build tree clean of the last mutation's objects.
    if not a.keep and not a.scratch:
        shutil.rmtree(scratch, ignore_errors=True)
    return 0 if caught == len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
