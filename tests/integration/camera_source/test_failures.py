"""camera_source under the stream's failures, real processes on loopback (domain 36, UDP
ports 25360-25369): no stream at start, then one; a late receiver of a stream whose SPS/PPS
come every 10 s; the stream stopping and coming back at another resolution; garbage on the
port. Each must show as a state on camera/status (and in the log), never hang, and recover
by itself. The bounds are the configured timeouts (stream.timeout_s 2 s, status every 1 s)
plus a wide margin for a loaded 2-core machine."""
import time
import unittest

from camsrc import Echo, camera_source, garbage, stand_in

PORT = 25360
GCS = 25361  # the stand-in's MAVLink goes here; nobody listens


def state(name):
    return lambda s: s["state"] == name


class Failures(unittest.TestCase):
    def setUp(self):
        self.status = Echo("camera/status")
        self.images = Echo("camera/image")
        self.procs = []

    def tearDown(self):
        for p in reversed(self.procs):
            p.stop()
        self.status.close()
        self.images.close()

    def start(self, p):
        self.procs.append(p)
        return p

    def test_absent_then_stopped_then_resumed_at_another_size_then_garbage(self):
        cam = self.start(camera_source(PORT))
        self.assertTrue(cam.wait_for("ready", 30), cam.output())
        # No stream: NO_STREAM, and the status keeps coming (the node does not block).
        s = self.status.wait(state("STREAM_NO_STREAM"), 15)
        self.assertIsNotNone(s, cam.output())
        t = time.monotonic()
        self.assertIsNotNone(self.status.wait(state("STREAM_NO_STREAM"), 10, since=t + 0.5))
        # The stream appears: frames.
        sim = self.start(stand_in(GCS, PORT))
        t_start = time.monotonic()
        s = self.status.wait(state("STREAM_STREAMING"), 30, since=t_start)
        self.assertIsNotNone(s, cam.output() + "\n" + sim.output())
        print(f"stream appeared -> STREAMING after {time.monotonic() - t_start:.2f} s")
        self.assertIsNotNone(self.images.wait(lambda m: m["width"] == 640, 10, since=t_start))
        # It stops: STOPPED within the timeout (2 s) plus margin.
        rc, _ = sim.stop()
        self.assertEqual(rc, 0, sim.output())
        t_stop = time.monotonic()
        s = self.status.wait(state("STREAM_STOPPED"), 10, since=t_stop)
        self.assertIsNotNone(s, cam.output())
        print(f"stream stopped -> STOPPED after {time.monotonic() - t_stop:.2f} s (timeout 2 s)")
        # It comes back at 320 x 240 (a new encoder: new SSRC, sequence and size): frames again,
        # the change counted, the intrinsics scaled from the 640 x 480 calibration.
        sim2 = self.start(stand_in(GCS, PORT, "--video-width", 320, "--video-height", 240))
        t_back = time.monotonic()
        im = self.images.wait(lambda m: m["width"] == 320, 30, since=t_back)
        self.assertIsNotNone(im, cam.output() + "\n" + sim2.output())
        print(f"stream back at 320x240 -> frames after {time.monotonic() - t_back:.2f} s")
        self.assertAlmostEqual(im["fx_px"], 381.3611496 / 2, places=3)
        s = self.status.wait(lambda s: s["state"] == "STREAM_STREAMING" and s["width"] == 320, 10, since=t_back)
        self.assertIsNotNone(s)
        self.assertEqual(s["resolution_changes"], 1)
        # Garbage on the port while streaming: counted, dropped, frames go on, no crash.
        t_g = time.monotonic()
        garbage(PORT, 2000)
        n_before = len(self.images.after(t_g))
        time.sleep(2.0)
        self.assertGreater(len(self.images.after(t_g)) - n_before, 10, "frames stopped after garbage")
        s = self.status.wait(lambda s: s["bad_packets"] >= 1900, 10, since=t_g)
        self.assertIsNotNone(s, cam.output())
        self.assertEqual(s["decoder_restarts"], 0)
        self.assertIn("not our H.264 RTP", cam.output())
        # And it stops cleanly, at once.
        rc, took = cam.stop()
        self.assertEqual(rc, 0, cam.output())
        self.assertLess(took, 5.0)

    def test_late_receiver_waits_for_the_keyframe(self):
        # The stream runs before camera_source starts, with SPS/PPS and keyframes every 10 s as
        # BlueOS's rtph264pay config-interval=10: nothing is decodable until the next one.
        sim = self.start(stand_in(GCS, PORT + 5, "--video-keyframe-s", 10))
        self.assertTrue(sim.wait_for("ready", 30), sim.output())
        time.sleep(1.5)  # past the first keyframe
        cam = self.start(camera_source(PORT + 5))
        self.assertTrue(cam.wait_for("ready", 30), cam.output())
        t0 = time.monotonic()
        s = self.status.wait(state("STREAM_WAITING_KEYFRAME"), 15)
        self.assertIsNotNone(s, cam.output())
        s = self.status.wait(state("STREAM_STREAMING"), 25)
        self.assertIsNotNone(s, cam.output())
        waited = time.monotonic() - t0
        print(f"late receiver: WAITING_KEYFRAME, then STREAMING after {waited:.2f} s (keyframes every 10 s)")
        self.assertLess(waited, 20.0)

    def test_no_stream_stops_cleanly(self):
        cam = self.start(camera_source(PORT + 7))
        self.assertTrue(cam.wait_for("ready", 30), cam.output())
        self.assertIsNotNone(self.status.wait(state("STREAM_NO_STREAM"), 15))
        rc, took = cam.stop()
        self.assertEqual(rc, 0, cam.output())
        self.assertLess(took, 5.0)
        print(f"no stream: SIGTERM -> exit 0 in {took:.2f} s")


if __name__ == "__main__":
    unittest.main()
