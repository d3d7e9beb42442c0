"""Static checks of the deployment files: the compose file (as Debian's docker-compose 1.29
resolves it, per role), the Dockerfile, the systemd unit and the Cyclone DDS configurations
refer to things that exist and are well-formed. The containers themselves run in
tests/integration/containers."""
import os
import re
import shlex
import shutil
import subprocess
import unittest
import xml.etree.ElementTree as ET

import yaml

ROOT = os.environ.get("COHELM_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "../../..")))
BIN = os.environ.get("COHELM_BIN_DIR", "")
SERVICES = {"vehicle_io", "vision", "control", "haptic_console", "recorder", "trial"}


def compose_config(*args: str, env: dict | None = None) -> dict:
    """The compose file as Debian's docker-compose 1.29 resolves it (interpolation, env files)."""
    exe = shutil.which("docker-compose", path="/usr/sbin:/usr/bin:/sbin:/bin")
    if exe is None:
        raise AssertionError("docker-compose not found: install the Debian package docker-compose (./cohelm deps)")
    clean = {k: v for k, v in os.environ.items() if not k.startswith(("COHELM_", "COMPOSE_", "SURFACE_IP", "VEHICLE_IP"))}
    p = subprocess.run([exe, "-f", os.path.join(ROOT, "docker/docker-compose.yml"), *args, "config"],
                       capture_output=True, text=True, env=dict(clean, **(env or {})), cwd=ROOT)
    if p.returncode != 0:
        raise AssertionError(f"docker-compose config {' '.join(args)}: {p.stderr.strip()}")
    return yaml.safe_load(p.stdout)


def command_of(svc: dict) -> list[str]:
    words = []
    for key in ("entrypoint", "command"):
        v = svc.get(key) or []
        words += shlex.split(v) if isinstance(v, str) else list(v)
    return words


class Compose(unittest.TestCase):
    def setUp(self):
        with open(os.path.join(ROOT, "docker/docker-compose.yml")) as f:
            self.doc = yaml.safe_load(f)

    def test_no_top_level_name_and_a_project_name_from_env(self):
        # docker-compose 1.29 rejects `name:` ("does not match any of the regexes: '^x-'")
        self.assertNotIn("name", self.doc)
        env = open(os.path.join(ROOT, "docker/.env")).read()
        self.assertRegex(env, r"(?m)^COMPOSE_PROJECT_NAME=cohelm$")

    def test_services_run_project_binaries_with_existing_configs(self):
        services = compose_config()["services"]
        self.assertGreaterEqual(set(services), {"vehicle_io", "vision", "control", "haptic_console", "recorder", "trial"})
        for name, svc in services.items():
            cmd = command_of(svc)
            binary = os.path.basename(cmd[0])
            self.assertEqual(binary, name)
            self.assertTrue(cmd[0].startswith("/opt/cohelm/build/bin/"), name)
            if BIN:
                self.assertTrue(os.path.exists(os.path.join(BIN, binary)), f"{binary} is not built")
            cfg = cmd[cmd.index("--config") + 1]
            self.assertTrue(os.path.exists(os.path.join(ROOT, cfg.replace("/opt/cohelm/", ""))), cfg)
            self.assertEqual(svc["network_mode"], "host", name)
            self.assertEqual(svc["stop_signal"], "SIGTERM", name)
            self.assertEqual(svc["restart"], "no" if name == "trial" else "on-failure", name)
            uri = svc["environment"]["CYCLONEDDS_URI"]
            self.assertEqual(uri, "file:///opt/cohelm/deploy/cyclonedds/loopback.xml", name)
            build = svc["build"]
            self.assertTrue(os.path.exists(os.path.join(build["context"], build["dockerfile"])))

    def test_roles_use_the_robot_and_surface_configs_with_addresses_from_the_env(self):
        roles = {"robot": ({"vehicle_io"}, "robot.xml"),
                 "surface": ({"vision", "control", "haptic_console", "recorder"}, "surface.xml")}
        for role, (services, xml) in roles.items():
            envfile = os.path.join(ROOT, "docker", f"{role}.env")
            text = open(envfile).read()
            self.assertRegex(text, rf"(?m)^COMPOSE_PROFILES={role}$")
            extra = ["-f", os.path.join(ROOT, "docker/joystick.yml")] if role == "surface" else []
            doc = compose_config(*extra, "--env-file", envfile,
                                 env={"SURFACE_IP": "10.9.8.1", "VEHICLE_IP": "10.9.8.2"})
            for name in services:
                svc = doc["services"][name]
                self.assertIn(role, svc["profiles"], name)
                env = svc["environment"]
                self.assertEqual(env["CYCLONEDDS_URI"], f"file:///opt/cohelm/deploy/cyclonedds/{xml}", name)
                self.assertEqual(env["SURFACE_IP" if role == "robot" else "VEHICLE_IP"],
                                 "10.9.8.1" if role == "robot" else "10.9.8.2", name)
            self.assertTrue(os.path.exists(os.path.join(ROOT, "deploy/cyclonedds", xml)))
        surface = compose_config("-f", os.path.join(ROOT, "docker/joystick.yml"), "--env-file",
                                 os.path.join(ROOT, "docker/surface.env"))["services"]["haptic_console"]
        self.assertEqual(command_of(surface)[-2:], ["--device", "sdl"])


class Dockerfile(unittest.TestCase):
    def setUp(self):
        self.text = open(os.path.join(ROOT, "docker/Dockerfile")).read()
        parts = re.split(r"(?m)^FROM ", self.text)
        self.stages = {p.split()[2]: p for p in parts[1:]}

    def test_two_stages_on_debian_12(self):
        self.assertEqual(list(self.stages), ["build", "runtime"])
        for stage in self.stages.values():
            self.assertTrue(stage.startswith("docker.io/library/debian:12 AS "), stage[:60])
        self.assertIn("docker/build-packages.txt", self.stages["build"])
        self.assertIn("cmake --build", self.stages["build"])

    def test_runtime_stage_has_no_compilers_and_no_root(self):
        rt = self.stages["runtime"]
        self.assertNotIn("build-packages", rt)
        for word in ("build-essential", "cmake", "g++", "-dev"):
            self.assertNotIn(word, rt)
        self.assertRegex(rt, r"(?m)^USER cohelm$")
        self.assertIn("COPY --from=build /out/runtime-packages.txt", rt)

    def test_build_packages_are_in_the_package_list(self):
        listed = set(read_names("deploy/debian-packages.txt"))
        self.assertLessEqual(set(read_names("docker/build-packages.txt")), listed)

    def test_dockerignore_keeps_build_runs_and_git_out(self):
        lines = [ln.strip() for ln in open(os.path.join(ROOT, ".dockerignore")) if ln.strip() and not ln.startswith("#")]
        self.assertEqual(lines[0], "*", "whitelist: everything out, then what the build needs")
        allowed = {ln[1:].rstrip("/") for ln in lines if ln.startswith("!")}
        self.assertFalse(allowed & {"build", "runs", ".git", "tests"}, allowed)
        for needed in ("CMakeLists.txt", "cmake", "common", "idl", "services", "deploy", "tools/topic",
                       "docker/build-packages.txt"):
            self.assertIn(needed, allowed)
        # the image tag's hash covers exactly the context and the Dockerfile
        script = open(os.path.join(ROOT, "tools/containers.sh")).read()
        hashed = set(re.search(r"(?ms)^CT_CONTEXT=\((.*?)\)", script).group(1).split())
        self.assertEqual(hashed, allowed | {"docker/Dockerfile"})


def read_names(rel: str) -> list[str]:
    out = []
    for line in open(os.path.join(ROOT, rel)):
        line = line.split("#", 1)[0].strip()
        if line:
            out.append(line)
    return out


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
