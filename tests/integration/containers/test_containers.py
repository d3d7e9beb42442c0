"""The compose deployment for real: Debian's podman (runc, docker/containers.conf) driven by
Debian's docker-compose 1.29 through podman's Docker API, the images of docker/Dockerfile.

- Image (the fixture of the others): tools/containers.sh image builds the images if the build
  context changed (else it is a cache hit); the runtime image has no compiler and runs as an
  unprivileged user.
- Demo: `tools/demo.sh --containers`, one CC trial of s_curve: every service its own
  container (vehicle_io, vision, control, haptic_console, recorder; the trial runner a one-shot
  container), the run folder as the plain demo writes it, every container stopped with exit 0,
  and nothing of the compose project left afterwards (containers, pods, networks, API service).
- Interrupt: Ctrl-C (SIGINT to the demo's process group) while the trial runs: exit 130 and
  nothing left.
- Restart: vehicle_io, vision, control and haptic_console in four containers, the trial runner
  on the host over loopback; control's process is SIGKILLed mid-trial (a crash, not a `stop`):
  compose's restart policy (on-failure, applied by podman) brings the container back, control
  re-discovers and the CC trial still reaches the goal.

Missing programs fail naming their Debian package (they are in deploy/debian-packages.txt);
a machine that cannot run rootful containers (not root) is skipped saying why, as field_tether
does; COHELM_CONTAINER_TESTS=skip skips all of them on purpose (documented in the README)."""
import glob
import json
import os
import shutil
import subprocess
import tempfile
import threading
import time
import unittest
from pathlib import Path

ROOT = Path(os.environ["COHELM_SOURCE_DIR"])
BIN = Path(os.environ["COHELM_BIN_DIR"])
TOOL = str(ROOT / "tools" / "containers.sh")
DEBIAN_PATH = "/usr/sbin:/usr/bin:/sbin:/bin"
CONF = str(ROOT / "docker" / "containers.conf")


def prerequisites():
    """Raises SkipTest where this machine cannot or must not run them; fails on a missing package."""
    if os.environ.get("COHELM_CONTAINER_TESTS") == "skip":
        raise unittest.SkipTest("COHELM_CONTAINER_TESTS=skip")
    for prog, pkg in (("podman", "podman"), ("runc", "runc"), ("docker-compose", "docker-compose"),
                      ("debootstrap", "debootstrap")):
        if shutil.which(prog, path=DEBIAN_PATH) is None:
            raise AssertionError(f"{prog} not found: install the Debian package {pkg} (./cohelm deps)")
    if os.geteuid() != 0:
        raise unittest.SkipTest("needs root (rootful podman with host networking)")


def domain() -> str:
    """The DDS domain CMake claimed for this test (cohelm_claim_domain): one per test, checked."""
    d = os.environ.get("COHELM_DOMAIN")
    if not d:
        raise RuntimeError("COHELM_DOMAIN is unset: run these through ctest (it_containers_*), which sets it")
    return d


def env(**extra):
    e = {k: v for k, v in os.environ.items() if not k.startswith(("COMPOSE_", "DOCKER_HOST"))}
    e.update(CONTAINERS_CONF=CONF, CYCLONEDDS_URI=f"file://{ROOT}/deploy/cyclonedds/loopback.xml",
             PATH=DEBIAN_PATH + ":" + e.get("PATH", ""))
    e.update(extra)
    return e


def sh(argv, timeout=120, **kw):
    p = subprocess.run(argv, capture_output=True, text=True, timeout=timeout, **kw)
    return p.returncode, p.stdout + p.stderr


def podman(*args, timeout=60):
    return sh(["podman", *args], timeout=timeout, env=env())


def image() -> str:
    # The tag is the last line of stdout; the build's log goes to stderr (a fresh build logs
    # "containers: image built in N s" after it, so the two must not be mixed).
    p = subprocess.run([TOOL, "image"], capture_output=True, text=True, timeout=3500, env=env(), cwd=ROOT)
    if p.returncode != 0:
        raise AssertionError(f"tools/containers.sh image failed:\n{(p.stdout + p.stderr)[-3000:]}")
    return p.stdout.strip().splitlines()[-1]


def leftovers(project: str) -> str:
    rc, out = sh([TOOL, "leftovers", project], env=env())
    assert rc == 0, out
    return out.strip()


def api_services() -> set[int]:
    """pids of podman API services started by tools/containers.sh (socket in /tmp/cohelm-podman-api.*)."""
    pids = set()
    for d in glob.glob("/proc/[0-9]*/cmdline"):
        try:
            cmd = open(d, "rb").read().split(b"\0")
        except OSError:
            continue
        if b"service" in cmd and any(b"/tmp/cohelm-podman-api." in c for c in cmd):
            pids.add(int(d.split("/")[2]))
    return pids


class Image(unittest.TestCase):
    """The fixture: the images exist afterwards (built, or found by the context hash)."""

    def test_the_runtime_image_is_built_without_compilers_and_runs_unprivileged(self):
        prerequisites()
        t0 = time.monotonic()
        tag = image()
        print(f"image {tag} ready in {time.monotonic() - t0:.0f} s", flush=True)
        rc, out = podman("run", "--rm", "--network", "none", tag, "sh", "-c",
                         "id -u; for p in gcc g++ cc c++ cmake ninja; do command -v $p || true; done")
        self.assertEqual(rc, 0, out)
        lines = out.split()
        self.assertEqual(lines[0], "10001", out)
        self.assertEqual(lines[1:], [], f"compilers in the runtime image: {lines[1:]}")
        rc, out = podman("image", "inspect", "-f", "{{.Config.User}} {{index .Config.Labels \"org.opencontainers.image.version\"}}", tag)
        self.assertEqual(rc, 0, out)
        user, version = out.split()
        self.assertEqual(user, "cohelm")
        # tagged with this tree's version; the label keeps the version it was built at (the
        # same build context: a later commit that changed none of its files reuses the image)
        rc, want = sh(["git", "-C", str(ROOT), "describe", "--tags", "--always", "--dirty"])
        self.assertEqual(tag, f"localhost/cohelm:{want.strip()}")
        self.assertNotEqual(version, "unknown")


class Demo(unittest.TestCase):
    PROJECT = "cohelmit80"

    @classmethod
    def setUpClass(cls):
        prerequisites()
        cls.tmp = tempfile.TemporaryDirectory(prefix="cohelm_containers_demo_")
        cls.run_dir = Path(cls.tmp.name) / "run"
        cls.run_dir.mkdir()
        cls.api_before = api_services()
        t0 = time.monotonic()
        cls.rc, cls.out = sh([str(ROOT / "tools" / "demo.sh"), "--containers", "--scenario", "s_curve", "--modes", "CC",
                              "--out", str(cls.run_dir)], timeout=600, cwd=ROOT,
                             env=env(COHELM_DOMAIN=domain(), COHELM_PROJECT=cls.PROJECT, MPLBACKEND="Agg",
                                     COHELM_BUILD_DIR=str(BIN.parent)))
        cls.seconds = time.monotonic() - t0
        print(cls.out[-3000:], f"\ncontainerised demo (one CC trial): {cls.seconds:.0f} s", flush=True)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_the_demo_succeeds_with_every_container_stopped_cleanly(self):
        self.assertEqual(self.rc, 0, self.out[-3000:])
        logs = self.run_dir / "logs"
        for svc in ("vehicle_io", "vision", "control", "haptic_console", "recorder"):
            self.assertIn(f"demo: {svc} stopped cleanly", self.out)
            self.assertIn("stopped (exit 0)", (logs / f"{svc}.log").read_text(errors="replace"), svc)
        self.assertIn("compose project cohelmit80", self.out)

    def test_the_run_folder_is_the_plain_demos(self):
        self.assertEqual(self.rc, 0, self.out[-2000:])
        summary = json.loads((self.run_dir / "summary.json").read_text())
        self.assertEqual([t["mode"] for t in summary], ["CC"])
        cc = summary[0]
        self.assertTrue(cc["completed"], cc)
        self.assertGreater(cc["assist_active_fraction"], 0.5, cc)
        # live CC on s_curve: e2 about 0.0063 m on the host (it_demo); the same images and cores
        self.assertLess(cc["rmse_e2_m"], 0.02, cc)
        self.assertIn("## Latency budget, camera to thrusters", (self.run_dir / "report.md").read_text())
        meta = json.loads((self.run_dir / "recording" / "meta.json").read_text())
        for topic in ("camera/image", "vehicle/state", "vision/path", "operator/input", "control/command"):
            self.assertGreater(meta["samples"][topic], 0, topic)
        # the containers wrote as uid 10001; the folder is given back to its owner
        owner = self.run_dir.stat().st_uid
        for p in self.run_dir.rglob("*"):
            self.assertEqual(p.stat().st_uid, owner, p)

    def test_nothing_is_left_running(self):
        self.assertEqual(leftovers(self.PROJECT), "")
        self.assertEqual(api_services() - self.api_before, set(), "a podman API service was left running")


class Interrupt(unittest.TestCase):
    """Ctrl-C on `demo --containers` once the services run: every container stopped and
    removed, the API service gone, exit 130 (as the plain demo)."""
    PROJECT = "cohelmit82"

    def test_ctrl_c_leaves_nothing_behind(self):
        prerequisites()
        api_before = api_services()
        tmp = tempfile.TemporaryDirectory(prefix="cohelm_containers_int_")
        self.addCleanup(tmp.cleanup)
        demo = subprocess.Popen([str(ROOT / "tools" / "demo.sh"), "--containers", "--scenario", "s_curve", "--modes",
                                 "CC", "--out", tmp.name], cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, start_new_session=True,
                                env=env(COHELM_DOMAIN=domain(), COHELM_PROJECT=self.PROJECT, MPLBACKEND="Agg"))
        self.addCleanup(lambda: demo.poll() is None and demo.kill())
        lines = []
        reader = threading.Thread(target=lambda: lines.extend(iter(demo.stdout.readline, "")), daemon=True)
        reader.start()
        t0 = time.monotonic()
        while not any("running the trials" in ln for ln in lines):
            self.assertIsNone(demo.poll(), "".join(lines)[-2000:])
            self.assertLess(time.monotonic() - t0, 300, "".join(lines)[-2000:])
            time.sleep(0.2)
        time.sleep(3)
        running = leftovers(self.PROJECT)
        self.assertIn("vehicle_io", running)
        os.killpg(demo.pid, 2)  # Ctrl-C in the terminal: SIGINT to the foreground group
        rc = demo.wait(timeout=120)
        reader.join(timeout=10)
        self.assertEqual(rc, 130, "".join(lines)[-2000:])
        self.assertEqual(leftovers(self.PROJECT), "")
        self.assertEqual(api_services() - api_before, set(), "a podman API service was left running")


class Restart(unittest.TestCase):
    PROJECT = "cohelmit81"
    SERVICES = ["vehicle_io", "vision", "control", "haptic_console"]

    def compose(self, *args, timeout=180):
        return sh([TOOL, "compose", *args], timeout=timeout, cwd=ROOT,
                  env=env(COHELM_DOMAIN=domain(), COHELM_PROJECT=self.PROJECT, COMPOSE_PROFILES="robot,surface",
                          COHELM_IMAGE=self.tag, COHELM_VEHICLE_IO_ARGS="--set sim.scenario=s_curve"))

    def container(self, service):
        rc, out = podman("ps", "-a", "-q", "--filter", f"label=com.docker.compose.project={self.PROJECT}",
                         "--filter", f"label=com.docker.compose.service={service}")
        return out.split()[0] if rc == 0 and out.split() else ""

    def state(self, service):
        rc, out = podman("inspect", "-f", "{{.State.Running}} {{.State.Pid}} {{.RestartCount}}", self.container(service))
        running, pid, restarts = out.split()
        return running == "true", int(pid), int(restarts)

    def log(self, service):
        return podman("logs", self.container(service))[1]

    def wait(self, what, cond, timeout):
        t0 = time.monotonic()
        while time.monotonic() - t0 < timeout:
            if cond():
                return time.monotonic() - t0
            time.sleep(0.2)
        self.fail(f"{what}: not within {timeout} s")

    def setUp(self):
        prerequisites()
        self.tag = image()
        self.addCleanup(self.down)
        rc, out = self.compose("up", "-d", "--no-build", *self.SERVICES)
        self.assertEqual(rc, 0, out)

    def down(self):
        rc, out = self.compose("down", "--remove-orphans")
        self.assertEqual(rc, 0, out)
        self.assertEqual(leftovers(self.PROJECT), "")

    def test_a_killed_service_is_restarted_by_the_policy_and_the_loop_resumes(self):
        for s in self.SERVICES:
            self.wait(f"{s} ready", lambda s=s: "] ready" in self.log(s), 90)
        tmp = tempfile.mkdtemp(prefix="cohelm_containers_restart_")
        self.addCleanup(shutil.rmtree, tmp, True)
        trial = subprocess.Popen([str(BIN / "trial"), "live", "--modes", "CC", "--scenario", "s_curve", "--out", tmp],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                 env=env(COHELM_DOMAIN=domain(), COHELM_SOURCE_DIR=str(ROOT)))
        self.addCleanup(lambda: trial.poll() is None and trial.kill())
        lines = []
        reader = threading.Thread(target=lambda: lines.extend(iter(trial.stdout.readline, "")), daemon=True)
        reader.start()
        self.wait("the CC trial started", lambda: any("): started" in ln for ln in lines), 90)
        time.sleep(6)  # about a third of the trial (s_curve CC takes 18-20 s to the goal)
        self.assertIsNone(trial.poll(), "the trial ended before the kill")
        self.assertFalse(any("goal in" in ln for ln in lines), "the trial reached the goal before the kill")
        running, pid, restarts = self.state("control")
        self.assertTrue(running)
        os.kill(pid, 9)  # a crash of the process inside the container
        t_kill = time.monotonic()
        back = self.wait("control's container restarted by its policy",
                         lambda: (lambda r: r[0] and r[1] != pid and r[2] > restarts)(self.state("control")), 60)
        ready = self.wait("control ready again", lambda: self.log("control").count("] ready") >= 2, 60)
        print(f"control SIGKILLed: running again after {back:.1f} s, ready {time.monotonic() - t_kill:.1f} s after "
              f"the kill (restart count {self.state('control')[2]})", flush=True)
        trial.wait(timeout=240)
        reader.join(timeout=10)
        out = "".join(lines)
        print(out[-1500:], flush=True)
        self.assertEqual(trial.returncode, 0, out[-2000:])
        cc = json.loads((Path(tmp) / "summary.json").read_text())[0]
        self.assertTrue(cc["completed"], cc)  # the vehicle stops in failsafe without control
        for s in ("vehicle_io", "vision", "haptic_console"):
            self.assertEqual(self.state(s)[2], 0, f"{s} restarted too")
        self.assertGreater(ready, 0.0)


if __name__ == "__main__":
    unittest.main()
