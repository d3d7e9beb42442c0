"""Helpers of the camera_source integration tests: real processes, real UDP, real DDS."""
import json
import os
import signal
import socket
import subprocess
import threading
import time
from pathlib import Path

ROOT = Path(os.environ["COHELM_SOURCE_DIR"])
BIN = Path(os.environ["COHELM_BIN_DIR"])


class Proc:
    """A project binary with its output kept (and echoed on failure by the test)."""

    def __init__(self, name, *args):
        self.name = name
        self.p = subprocess.Popen([str(BIN / name), *map(str, args)], stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, errors="replace")
        self.lines = []
        self._t = threading.Thread(target=self._read, daemon=True)
        self._t.start()

    def _read(self):
        for line in self.p.stdout:
            self.lines.append(line.rstrip("\n"))

    def output(self):
        return "\n".join(self.lines)

    def wait_for(self, text, timeout):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if any(text in l for l in self.lines):
                return True
            if self.p.poll() is not None:
                time.sleep(0.2)
                return any(text in l for l in self.lines)
            time.sleep(0.05)
        return False

    def stop(self, sig=signal.SIGTERM, timeout=10.0):
        """Signals the process and returns (exit status, seconds it took)."""
        if self.p.poll() is not None:
            self._t.join(2.0)
            self.p.stdout.close()
            return self.p.returncode, 0.0
        t0 = time.monotonic()
        self.p.send_signal(sig)
        try:
            rc = self.p.wait(timeout)
        except subprocess.TimeoutExpired:
            self.p.kill()
            rc = self.p.wait()
        took = time.monotonic() - t0
        self._t.join(2.0)
        self.p.stdout.close()
        return rc, took


class Echo:
    """cohelm-topic echo TOPIC --json in the background: every sample with its arrival time."""

    def __init__(self, topic):
        self.samples = []  # (monotonic arrival, dict)
        self.p = subprocess.Popen([str(BIN / "cohelm-topic"), "echo", topic, "--json"], stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL, text=True)
        self._t = threading.Thread(target=self._read, daemon=True)
        self._t.start()

    def _read(self):
        for line in self.p.stdout:
            try:
                self.samples.append((time.monotonic(), json.loads(line)))
            except ValueError:
                pass

    def wait(self, pred, timeout, since=0.0):
        """The first sample after `since` (monotonic) for which pred holds, or None."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            for t, s in list(self.samples):
                if t >= since and pred(s):
                    return s
            time.sleep(0.05)
        return None

    def after(self, since):
        return [s for t, s in list(self.samples) if t >= since]

    def close(self):
        self.p.terminate()
        try:
            self.p.wait(5)
        except subprocess.TimeoutExpired:
            self.p.kill()
            self.p.wait()
        self._t.join(2.0)
        self.p.stdout.close()


def stand_in(gcs_port, video_port, *extra):
    """ardusub_sim on the u_path scenario streaming its camera to 127.0.0.1:video_port."""
    return Proc("ardusub_sim", "--gcs", f"127.0.0.1:{gcs_port}", "--scenario", "u_path", "--video-port", video_port,
                *extra)


def camera_source(port, *extra):
    return Proc("camera_source", "--set", f"stream.port={port}", "--set", "camera.calibration=ardusub_sim", *extra)


def garbage(port, n, seed=1):
    """n datagrams that are not our stream: random bytes, RTP of another payload type, RTP
    with broken H.264, truncated headers."""
    import random
    rnd = random.Random(seed)
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    for i in range(n):
        kind = i % 4
        if kind == 0:
            d = bytes(rnd.getrandbits(8) for _ in range(rnd.randint(1, 1400)))
        elif kind == 1:
            d = bytes([0x80, 97]) + bytes(rnd.getrandbits(8) for _ in range(200))
        elif kind == 2:
            d = bytes([0x80, 96, 0, i & 0xff, 0, 0, 0, 0, 1, 2, 3, 4, 0xf9]) + bytes(100)
        else:
            d = bytes([0x80, 96, 0])
        s.sendto(d, ("127.0.0.1", port))
        if i % 50 == 0:
            time.sleep(0.002)
    s.close()
