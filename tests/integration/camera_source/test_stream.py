"""The camera path of a real vehicle, end to end with the real processes on loopback:
ardusub_sim renders its camera and streams it as H.264 RTP (x264enc, rtph264pay) ->
camera_source (UDP, relay, the GStreamer decoder process) -> camera/image (JPEG) ->
vision -> vision/path, with vehicle_io --backend mavlink flying the stand-in (vision needs
vehicle/state's camera distance, which comes from ArduSub's SCALED_PRESSURE2), and the
stand-in's sim/truth (--bus) to check what vision sees. Domain 35, UDP ports 25350-25359."""
import math
import unittest

from camsrc import Echo, Proc, camera_source, stand_in

MAV_PORT, VIDEO_PORT = 25350, 25351


class StreamToVision(unittest.TestCase):
    def test_h264_stream_reaches_vision_as_valid_path_observations(self):
        procs = []
        try:
            images, status, path, truth = Echo("camera/image"), Echo("camera/status"), Echo("vision/path"), \
                Echo("sim/truth")
            cam = camera_source(VIDEO_PORT)
            procs.append(cam)
            vis = Proc("vision")
            procs.append(vis)
            vio = Proc("vehicle_io", "--backend", "mavlink", "--set", "mavlink.host=127.0.0.1", "--set",
                       f"mavlink.port={MAV_PORT}")
            procs.append(vio)
            sim = stand_in(MAV_PORT, VIDEO_PORT, "--bus")
            procs.append(sim)
            for p in procs:
                self.assertTrue(p.wait_for("ready", 30), p.name + ":\n" + p.output())
            s = status.wait(lambda s: s["state"] == "STREAM_STREAMING", 30)
            self.assertIsNotNone(s, cam.output())
            self.assertTrue(s["stamp_is_arrival"])
            self.assertEqual((s["width"], s["height"]), (640, 480))
            im = images.wait(lambda m: True, 10)
            self.assertIsNotNone(im)
            self.assertEqual(im["encoding"], "ENCODING_JPEG")
            self.assertAlmostEqual(im["fx_px"], 381.3611496, places=3)
            # The stand-in starts at the path's start (the tape begins at the reference point:
            # NO_PATH); drive it forward along the first straight at 0.1 m/s and sideways at
            # 0.04 m/s, commands through vehicle_io and MAVLink, so the tape is in view and the
            # lateral error grows: each observation is compared with the truth of its frame.
            drive = Proc("cohelm-topic", "pub", "control/command", "--json",
                         '{"v_xi_m_s": 0.1, "v_eta_m_s": 0.04, "depth_m": -1}', "--rate", "50", "--count", "600")
            procs.append(drive)
            first = path.wait(lambda o: o["valid"], 40)
            self.assertIsNotNone(first, vis.output())
            t0 = path.samples[-1][0]
            obs = []
            for _ in range(300):
                obs = path.after(t0)
                if len(obs) >= 90:
                    break
                path.wait(lambda o: False, 0.1)
            self.assertGreaterEqual(len(obs), 90)
            valid = [o for o in obs if o["valid"]]
            self.assertGreaterEqual(len(valid) / len(obs), 0.8, [o.get("status") for o in obs][:20])
            truths = [t for t in truth.after(t0)]
            self.assertGreater(len(truths), 10)
            diffs = []
            for o in valid:
                t = min(truths, key=lambda t: abs(t["stamp_ns"] - o["frame_stamp_ns"]))
                diffs.append(abs(o["e2_m"] - t["e2_m"]))
            diffs.sort()
            spread = max(t["e2_m"] for t in truths) - min(t["e2_m"] for t in truths)
            print(f"vision from H.264: {len(valid)}/{len(obs)} valid; |e2 - truth e2| median {diffs[len(diffs) // 2]:.4f} m, "
                  f"p90 {diffs[int(0.9 * (len(diffs) - 1))]:.4f} m; truth e2 spans {spread:.3f} m")
            self.assertGreater(spread, 0.02)  # the comparison means something
            self.assertLess(diffs[int(0.9 * (len(diffs) - 1))], 0.015)
            rate = [m for m in images.after(t0)]
            self.assertGreater(len(rate), 30)
        finally:
            for p in reversed(procs):
                rc, took = p.stop()
                if p.name != "cohelm-topic":
                    self.assertEqual(rc, 0, p.name + " exit status:\n" + p.output()[-3000:])
            for e in (images, status, path, truth):
                e.close()


if __name__ == "__main__":
    unittest.main()
