"""A fresh Debian 12 machine has only what deploy/debian-packages.txt installs: every external
program the project starts must come from a package in that list (external_programs.py).
The check itself is tested: it reaches every kind of file, and removing a needed entry from
the list makes it fail naming the program."""
import os
import subprocess
import sys
import tempfile
import textwrap
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import external_programs as ep  # noqa: E402

ROOT = os.environ.get("COHELM_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "../../..")))
LIST = os.path.join(ROOT, "deploy/debian-packages.txt")


def without(package: str) -> str:
    """A copy of the package list with one entry removed; the caller deletes the file."""
    with open(LIST) as f:
        kept = [line for line in f if line.split("#", 1)[0].strip() != package]
    fd, path = tempfile.mkstemp(suffix=".txt")
    with os.fdopen(fd, "w") as f:
        f.writelines(kept)
    return path


class PackageList(unittest.TestCase):
    def test_every_program_the_project_starts_comes_from_the_list(self):
        findings, problems = ep.check(ROOT, LIST)
        self.assertEqual(problems, [], "\n".join(problems))
        self.assertGreater(len(findings), 20)

    def test_the_scan_reaches_every_kind_of_file(self):
        found = {u.program: u.where for u in ep.scan_tree(ROOT).uses}
        expect = {
            "import": "tests/integration/haptic_console/xvfb.hpp",  # C++ which()
            "Xvfb": "tests/integration/haptic_console/xvfb.hpp",
            "ddsperf": "tests/bench/",  # shell, after &
            "nproc": "cohelm",  # the entry script, inside $( )
            "git": "services/recorder/CMakeLists.txt",  # execute_process
            "clang-format": "tests/unit/CMakeLists.txt",  # find_program
            "/usr/bin/python3": "",  # add_test COMMAND, Python subprocess, PY=... in scripts
        }
        for prog, where in expect.items():
            self.assertIn(prog, found, f"the scan no longer sees {prog}")
            uses = [u.where for u in ep.scan_tree(ROOT).uses if u.program == prog]
            self.assertTrue(any(w.startswith(where) for w in uses), f"{prog}: {uses}")

    def test_removing_a_needed_entry_fails_naming_the_program(self):
        # import is the case a developer's machine hid once: ImageMagick installed by hand.
        for package, program in [("imagemagick", "import"), ("xvfb", "Xvfb"), ("cyclonedds-tools", "ddsperf"),
                                 ("git", "git"), ("clang-format", "clang-format"), ("cmake", "ctest")]:
            path = without(package)
            try:
                _, problems = ep.check(ROOT, path)
            finally:
                os.unlink(path)
            named = [p for p in problems if p.startswith(program + ":")]
            self.assertTrue(named, f"removing {package} went unnoticed: {problems}")

    def test_the_command_line_exits_non_zero_on_a_gap(self):
        path = without("imagemagick")
        try:
            p = subprocess.run(["/usr/bin/python3", os.path.join(os.path.dirname(__file__), "external_programs.py"),
                                "--root", ROOT, "--packages", path], capture_output=True, text=True, timeout=60)
        finally:
            os.unlink(path)
        self.assertEqual(p.returncode, 1, p.stdout + p.stderr)
        self.assertIn("import", p.stderr)
        self.assertIn("imagemagick-6.q16", p.stderr)


class ShellScan(unittest.TestCase):
    def programs(self, script: str) -> dict[str, bool]:
        scan = ep.Scan()
        ep.scan_shell(textwrap.dedent(script), "t.sh", scan)
        return {u.program: u.optional for u in scan.uses}

    def test_commands_in_every_position(self):
        got = self.programs("""\
            #!/usr/bin/env bash
            set -euo pipefail
            FOO=1 alpha --x | beta; gamma && delta || epsilon &
            out="$(zeta "$(eta)")"; if theta; then iota; fi
            while kappa; do lambda; done
            exec env A=1 mu
            timeout 5 nu
            PY=/usr/bin/xi
            "$PY" -c 1
            """)
        for p in ["alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa", "lambda",
                  "env", "mu", "timeout", "nu", "/usr/bin/xi"]:
            self.assertIn(p, got)
        self.assertNotIn("set", got)
        self.assertNotIn("exec", got)

    def test_not_commands(self):
        got = self.programs("""\
            helper() { echo hi; }
            helper
            case "$1" in
              test|-h) helper ;;
              build) echo b ;;
            esac
            for x in one two; do echo "$x"; done
            arr=(word other)
            ((i++))
            echo "$(( i + 1 ))"
            awk '{ for (i = 1; i <= NF; i++) print $(i+1) }' file
            cat <<'TXT'
            prose that names nothing
            TXT
            # a comment naming omicron
            "$BIN/service" --flag
            ./local.sh
            command -v pi >/dev/null 2>&1
            """)
        self.assertEqual(set(got) - {"awk", "cat", "pi"}, set(), got)
        self.assertTrue(got["pi"], "command -v is a probe, optional")
        self.assertFalse(got["awk"])

    def test_a_program_no_package_installs_fails(self):
        with tempfile.TemporaryDirectory() as d:
            subprocess.run(["git", "init", "-q", d], check=True)
            with open(os.path.join(d, "run.sh"), "w") as f:
                f.write("#!/bin/sh\nsed -n 1p x\ncohelm-no-such-program --now\n")
            empty = os.path.join(d, "packages.txt")
            with open(empty, "w") as f:
                f.write("# nothing\n")
            findings, problems = ep.check(d, empty)
        self.assertEqual(len(problems), 1, problems)
        self.assertIn("cohelm-no-such-program", problems[0])
        self.assertIn("not installed by any Debian package", problems[0])
        self.assertTrue(any(f.program == "sed" and f.ok for f in findings), "sed is in every Debian system")


if __name__ == "__main__":
    unittest.main()
