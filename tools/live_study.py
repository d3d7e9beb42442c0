#!/usr/bin/python3
"""The paper's study with people: each participant drives the scenario once in MC and once
in CC (crossover, counterbalanced by participant number unless the file says otherwise),
at a real joystick (haptic_console --device sdl) or the simulated one (--device sim, for
rehearsals and tests). After each trial the NASA-TLX and the attention VAS are asked in this
terminal and stored with the trial. The run folder is the same as an experiment's, so
tools/analyze.py reports it (with the workload and VAS figures).

  ./cohelm experiment --live --participants people.csv [--device sdl] [--scenario u_path]

people.csv: a header `participant[,label][,first]`; participant is a number, first is MC or
CC (default: MC first for odd numbers). The services are started here (and stopped at the
end) unless --no-services is given (then they must already run on the same DDS domain).
"""

import argparse
import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def read_line_raw():
    """One line from fd 0 without Python's buffering, so that the rest of the input stays
    for the questionnaire, which runs as a child on the same stdin. None at end of input."""
    buf = b""
    while True:
        c = os.read(0, 1)
        if not c:
            return None if not buf else buf.decode(errors="replace")
        if c == b"\n":
            return buf.decode(errors="replace")
        buf += c


def read_people(path: Path):
    people = []
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "participant" not in rows[0]:
        raise SystemExit(f"live_study: {path}: needs a header with a 'participant' column")
    for i, r in enumerate(rows, 2):
        try:
            p = int(r["participant"])
        except ValueError:
            raise SystemExit(f"live_study: {path}:{i}: participant '{r['participant']}' is not a number")
        first = (r.get("first") or ("MC" if p % 2 else "CC")).strip().upper()
        if first not in ("MC", "CC"):
            raise SystemExit(f"live_study: {path}:{i}: first '{first}' is not MC or CC")
        people.append({"participant": p, "label": (r.get("label") or "").strip(), "first": first})
    if len({p["participant"] for p in people}) != len(people):
        raise SystemExit(f"live_study: {path}: a participant number appears twice")
    return people


class Services:
    """The services of a live trial, each a process with its log, stopped with SIGTERM."""

    def __init__(self, bin_dir: Path, logs: Path, device: str, scenario: str):
        self.procs = []
        logs.mkdir(parents=True, exist_ok=True)
        specs = [("vehicle_io", ["--set", f"sim.scenario={scenario}"]), ("vision", []), ("control", []),
                 ("haptic_console", ["--device", device])]
        for name, args in specs:
            log = open(logs / f"{name}.log", "w")
            p = subprocess.Popen([str(bin_dir / name), *args], stdout=log, stderr=subprocess.STDOUT)
            self.procs.append((name, p, logs / f"{name}.log"))
        for name, p, log in self.procs:
            deadline = time.time() + 60
            while "] ready" not in log.read_text(errors="replace"):
                if p.poll() is not None or time.time() > deadline:
                    self.stop()
                    raise SystemExit(f"live_study: {name} did not start; see {log}")
                time.sleep(0.2)

    def stop(self) -> bool:
        ok = True
        for _, p, _ in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for name, p, log in self.procs:
            try:
                rc = p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                rc = p.wait()
            if rc != 0:
                print(f"live_study: {name} exited with {rc} (see {log})", file=sys.stderr)
                ok = False
        self.procs = []
        return ok


def merge(run: Path, trials: list):
    """One trials.csv for the study: the rows of every trial's own folder, the order fixed,
    the questionnaire columns added; time series and the map copied beside it."""
    rows, header = [], None
    for t in trials:
        with open(t["dir"] / "trials.csv", newline="") as f:
            r = list(csv.DictReader(f))
        if len(r) != 1:
            raise SystemExit(f"live_study: {t['dir']}/trials.csv: expected one trial, found {len(r)}")
        row = r[0]
        header = header or list(row.keys())
        row["order"] = str(t["order"])
        if t.get("answers"):
            for k, v in t["answers"]["trial_columns"].items():
                row[k] = v
        rows.append(row)
        src = t["dir"] / "timeseries" / f"p{row['participant']}_{row['mode']}.csv"
        (run / "timeseries").mkdir(parents=True, exist_ok=True)
        if src.exists():
            shutil.copy(src, run / "timeseries" / src.name)
        if (t["dir"] / "scenario.json").exists():
            shutil.copy(t["dir"] / "scenario.json", run / "scenario.json")
    extra = sorted({k for r in rows for k in r} - set(header))
    with open(run / "trials.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header + extra, restval="")
        w.writeheader()
        w.writerows(rows)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--participants", type=Path, required=True, help="CSV of participants")
    ap.add_argument("--out", type=Path, required=True, help="run folder")
    ap.add_argument("--device", choices=("sdl", "sim"), default="sdl")
    ap.add_argument("--scenario", default="u_path")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-services", action="store_true", help="the services already run")
    ap.add_argument("--build", type=Path, default=Path(os.environ.get("COHELM_BUILD_DIR", ROOT / "build")))
    args = ap.parse_args(argv)
    bin_dir = args.build / "bin"
    people = read_people(args.participants)
    run = args.out
    run.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("CYCLONEDDS_URI", f"file://{ROOT}/deploy/cyclonedds/loopback.xml")
    os.environ.setdefault("COHELM_SOURCE_DIR", str(ROOT))
    services = None if args.no_services else Services(bin_dir, run / "logs", args.device, args.scenario)
    recorder = None
    trials = []
    try:
        recorder = subprocess.Popen([str(bin_dir / "recorder"), "--out", str(run / "recording"),
                                     "--meta", f"scenario={args.scenario}", "--meta", "study=live"],
                                    stdout=open(run / "recorder.log", "w"), stderr=subprocess.STDOUT)
        for person in people:
            p = person["participant"]
            modes = [person["first"], "CC" if person["first"] == "MC" else "MC"]
            for order, mode in enumerate(modes, 1):
                label = f" ({person['label']})" if person["label"] else ""
                print(f"\n=== Participant {p}{label}, trial {order} of 2: {mode}. "
                      "Press Enter when ready (the trial starts at once).", flush=True)
                if read_line_raw() is None:
                    raise SystemExit("live_study: input ended; the study stops here")
                tdir = run / "trials" / f"p{p}_{mode}"
                rc = subprocess.call([str(bin_dir / "trial"), "live", "--modes", mode, "--participant", str(p),
                                      "--seed", str(args.seed), "--scenario", args.scenario, "--out", str(tdir)])
                if rc != 0:
                    raise SystemExit(f"live_study: the trial runner failed ({rc})")
                qfile = run / "questionnaire" / f"p{p}_{mode}.json"
                rc = subprocess.call(["/usr/bin/python3", str(ROOT / "tools" / "questionnaire.py"), "--out",
                                      str(qfile), "--seed", str(p * 10 + order), "--participant", str(p),
                                      "--mode", mode, "--force"])
                if rc != 0:
                    raise SystemExit("live_study: the questionnaire was not completed; the study stops here")
                trials.append({"dir": tdir, "order": order, "answers": json.loads(qfile.read_text())})
                merge(run, trials)  # after every trial, so an interruption keeps what was done
    finally:
        if recorder is not None:
            recorder.send_signal(signal.SIGTERM)
            recorder.wait(timeout=10)
        ok = services.stop() if services else True
    (run / "meta.json").write_text(json.dumps({"kind": "live study", "scenario": args.scenario,
                                               "device": args.device, "participants": len(people),
                                               "seed": args.seed}, indent=2) + "\n")
    if not ok:
        return 1
    return subprocess.call(["/usr/bin/python3", str(ROOT / "tools" / "analyze.py"), str(run)])


if __name__ == "__main__":
    sys.exit(main())
