"""`./cohelm up`: every default service reaches ready, SIGINT to the script (what Ctrl-C sends)
stops each service with SIGTERM so that it logs its clean stop and exits 0, the script exits
0, and no process of the run is left."""
import os
import re
import signal
import subprocess
import tempfile
import threading
import time
import unittest

ROOT = os.environ["COHELM_SOURCE_DIR"]
SERVICES = ["vehicle_io", "vision", "control", "haptic_console", "recorder"]


def descendants(root_pid: int) -> set[int]:
    """PIDs below root_pid (from /proc: parent links)."""
    children: dict[int, list[int]] = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(d))
    out, todo = set(), [root_pid]
    while todo:
        for c in children.get(todo.pop(), []):
            out.add(c)
            todo.append(c)
    return out


def alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


class Up(unittest.TestCase):
    def run_up(self, args):
        self.cwd = tempfile.TemporaryDirectory()  # the recorder writes runs/recordings here
        self.proc = subprocess.Popen([os.path.join(ROOT, "cohelm"), "up", *args], cwd=self.cwd.name,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                     start_new_session=True)
        self.lines: list[str] = []
        self.cv = threading.Condition()

        def reader():
            for line in self.proc.stdout:
                with self.cv:
                    self.lines.append(line.rstrip("\n"))
                    self.cv.notify_all()
            with self.cv:
                self.cv.notify_all()
        self.reader = threading.Thread(target=reader, daemon=True)
        self.reader.start()

    def tearDown(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
        self.cwd.cleanup()

    def wait_for(self, pattern: str, timeout: float) -> bool:
        rx = re.compile(pattern)
        deadline = time.monotonic() + timeout
        with self.cv:
            while not any(rx.search(line) for line in self.lines):
                left = deadline - time.monotonic()
                if left <= 0 or (self.proc.poll() is not None and not self.reader.is_alive()):
                    return False
                self.cv.wait(left)
        return True

    def output(self) -> str:
        with self.cv:
            return "\n".join(self.lines)

    def test_ctrl_c_stops_every_service_cleanly(self):
        self.run_up([])
        for s in SERVICES:  # the first start may include a no-op build
            self.assertTrue(self.wait_for(rf"^\[{s}\] .*\] ready", 120), f"{s} not ready:\n{self.output()}")
        procs = descendants(self.proc.pid)
        services = {p for p in procs if any(os.path.basename(os.readlink(f"/proc/{p}/exe")) == s
                                             for s in SERVICES) if alive(p)}
        self.assertEqual(len(services), len(SERVICES), self.output())

        os.kill(self.proc.pid, signal.SIGINT)
        rc = self.proc.wait(timeout=30)
        self.reader.join(timeout=10)
        out = self.output()
        self.assertEqual(rc, 0, out)
        for s in SERVICES:
            self.assertRegex(out, rf"(?m)^\[{s}\] .*stopped \(exit 0\)", f"{s} did not log a clean stop")
            self.assertRegex(out, rf"(?m)^cohelm up: {s} stopped \(exit 0\)$")
            self.assertNotRegex(out, rf"(?m)^\[{s}\] .*(SIGPIPE|Broken pipe|critical)")
        time.sleep(0.2)
        left = [p for p in procs if alive(p)]
        self.assertEqual(left, [], f"processes left after Ctrl-C: {left}")

    def test_a_service_that_ends_by_itself_is_reported_and_the_rest_stop_on_sigint(self):
        self.run_up(["control", "vision"])
        for s in ("control", "vision"):
            self.assertTrue(self.wait_for(rf"^\[{s}\] .*\] ready", 120), self.output())
        vision = [p for p in descendants(self.proc.pid)
                  if alive(p) and os.path.basename(os.readlink(f"/proc/{p}/exe")) == "vision"]
        self.assertEqual(len(vision), 1)
        os.kill(vision[0], signal.SIGKILL)
        self.assertTrue(self.wait_for(r"^cohelm up: vision ended by itself with status 137", 20), self.output())
        self.assertIsNone(self.proc.poll(), "up must keep the other services running")
        os.kill(self.proc.pid, signal.SIGTERM)
        rc = self.proc.wait(timeout=30)
        self.assertEqual(rc, 137, self.output())
        self.assertRegex(self.output(), r"(?m)^\[control\] .*stopped \(exit 0\)")


if __name__ == "__main__":
    unittest.main()


class TetherConfigs(unittest.TestCase):
    """robot.xml and surface.xml name the tether interface through $COHELM_TETHER_IF: Cyclone
    really uses it (a service comes up on lo, and refuses an interface that does not exist)."""

    def start(self, xml: str, iface: str) -> tuple[bool, str]:
        env = dict(os.environ, CYCLONEDDS_URI=f"file://{ROOT}/deploy/cyclonedds/{xml}", COHELM_TETHER_IF=iface,
                   SURFACE_IP="127.0.0.1", VEHICLE_IP="127.0.0.1",
                   COHELM_DOMAIN=os.environ["COHELM_TETHER_TEST_DOMAIN"])
        exe = os.path.join(os.environ["COHELM_BUILD_DIR"], "bin", "control")
        p = subprocess.Popen([exe], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        lines, ready = [], False
        deadline = time.monotonic() + 30
        for line in p.stdout:
            lines.append(line)
            if re.search(r"\] ready", line):
                ready = True
                break
            if time.monotonic() > deadline:
                break
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
        try:
            rest, _ = p.communicate(timeout=15)
        except subprocess.TimeoutExpired:
            p.kill()
            rest, _ = p.communicate()
        return ready and p.returncode == 0, "".join(lines) + (rest or "")

    def test_the_interface_comes_from_the_environment(self):
        for xml in ("robot.xml", "surface.xml"):
            ok, out = self.start(xml, "lo")
            self.assertTrue(ok, f"{xml} with COHELM_TETHER_IF=lo:\n{out}")
            ok, out = self.start(xml, "cohelm-none0")
            self.assertFalse(ok, f"{xml} ignored COHELM_TETHER_IF:\n{out}")
