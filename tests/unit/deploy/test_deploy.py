"""Static checks of the deployment files (no Docker engine runs here): the compose file, the
Dockerfile, the systemd unit and the Cyclone DDS configurations refer to things that exist
and are well-formed."""
import os
import re
import unittest
import xml.etree.ElementTree as ET

import yaml

ROOT = os.environ.get("COHELM_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "../../..")))
BIN = os.environ.get("COHELM_BIN_DIR", "")
SERVICES = {"vehicle_io", "vision", "control", "haptic_console", "recorder", "trial"}


class Compose(unittest.TestCase):
    def setUp(self):
        with open(os.path.join(ROOT, "docker/docker-compose.yml")) as f:
            self.doc = yaml.safe_load(f)

    def test_services_run_project_binaries_with_existing_configs(self):
        services = self.doc["services"]
        self.assertGreaterEqual(set(services), {"vehicle_io", "vision", "control", "haptic_console", "recorder"})
        for name, svc in services.items():
            cmd = svc["command"]
            binary = os.path.basename(cmd[0])
            self.assertIn(binary, SERVICES, name)
            self.assertTrue(cmd[0].startswith("/opt/cohelm/build/bin/"), name)
            if BIN:
                self.assertTrue(os.path.exists(os.path.join(BIN, binary)), f"{binary} is not built")
            cfg = cmd[cmd.index("--config") + 1]
            self.assertTrue(os.path.exists(os.path.join(ROOT, cfg.replace("/opt/cohelm/", ""))), cfg)
            self.assertEqual(svc["network_mode"], "host", name)
            self.assertEqual(svc["stop_signal"], "SIGTERM", name)
            uri = svc["environment"]["CYCLONEDDS_URI"]
            self.assertTrue(os.path.exists(os.path.join(ROOT, uri.replace("file:///opt/cohelm/", ""))), uri)
            build = svc["build"]
            self.assertTrue(os.path.exists(os.path.join(ROOT, "docker", build["context"], build["dockerfile"])))


class Dockerfile(unittest.TestCase):
    def test_installs_the_package_list_and_builds(self):
        text = open(os.path.join(ROOT, "docker/Dockerfile")).read()
        self.assertRegex(text, r"(?m)^FROM debian:12$", "Debian 12 base")
        self.assertIn("deploy/debian-packages.txt", text)
        self.assertIn("cmake --build build", text)


class Packages(unittest.TestCase):
    def test_package_list_is_well_formed(self):
        names = []
        for line in open(os.path.join(ROOT, "deploy/debian-packages.txt")):
            line = line.split("#", 1)[0].strip()
            if line:
                self.assertRegex(line, r"^[a-z0-9][a-z0-9+.-]+$")
                names.append(line)
        self.assertEqual(len(names), len(set(names)), "duplicates")
        for must in ("cyclonedds-dev", "cyclonedds-tools", "libopencv-dev", "libapriltag-dev", "python3-scipy"):
            self.assertIn(must, names)


class Systemd(unittest.TestCase):
    def test_unit_runs_an_instance_binary(self):
        text = open(os.path.join(ROOT, "deploy/systemd/cohelm@.service")).read()
        self.assertRegex(text, r"(?m)^ExecStart=/opt/cohelm/build/bin/%i --config /etc/cohelm/%i.yaml$")
        self.assertRegex(text, r"(?m)^KillSignal=SIGTERM$")
        self.assertRegex(text, r"(?m)^Restart=on-failure$")


class CycloneConfigs(unittest.TestCase):
    def test_configs_parse_and_disable_multicast(self):
        ns = {"c": "https://cdds.io/config"}
        for name in ("loopback.xml", "robot.xml", "surface.xml"):
            root = ET.parse(os.path.join(ROOT, "deploy/cyclonedds", name)).getroot()
            self.assertTrue(root.tag.endswith("CycloneDDS"), name)
            am = root.find("c:Domain/c:General/c:AllowMulticast", ns)
            self.assertIsNotNone(am, name)
            self.assertEqual(am.text, "false", name)
            peers = root.findall("c:Domain/c:Discovery/c:Peers/c:Peer", ns)
            self.assertTrue(peers, name)
        lo = ET.parse(os.path.join(ROOT, "deploy/cyclonedds/loopback.xml")).getroot()
        addrs = [p.get("address") for p in lo.iter("{https://cdds.io/config}Peer")]
        self.assertEqual(addrs, ["127.0.0.1"], "the loopback config must never name another host")


if __name__ == "__main__":
    unittest.main()
