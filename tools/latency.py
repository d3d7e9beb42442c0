#!/usr/bin/python3
"""The latency budget of a recording: per hop from camera capture to the thrusters, the
median, p99 and max (tools/analysis/cohelm_analysis/latency.py says how each hop is
measured).

  tools/latency.py RUN                 RUN/recording (or RUN itself) -> table on stdout, and
                                       a line with the pilot's markers (operator/input marker_count)
  tools/latency.py RUN --plot FILE     also a box plot of every hop
  tools/latency.py RUN --json FILE     also the figures as JSON

Exit status: 0 done, 2 missing or garbled recording (one message on stderr).
"""

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "analysis"))

from cohelm_analysis import latency  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, help="run folder (runs/<stamp>) or a recording folder")
    ap.add_argument("--plot", type=Path, help="write a box plot of every hop (PNG)")
    ap.add_argument("--json", type=Path, help="write the figures as JSON")
    args = ap.parse_args(argv)
    try:
        rec = latency.recording_dir(args.run)
        hops = latency.hops(rec)
    except latency.LatencyError as e:
        print(f"latency: error: {e}", file=sys.stderr)
        return 2
    sys.stdout.write(f"latency budget of {rec}\n\n" + latency.table(hops))
    sys.stdout.write("\n" + latency.markers_line(rec))  # the pilot's markers, with their time
    if args.plot:
        latency.plot(hops, args.plot)
    if args.json:
        args.json.write_text(json.dumps([h.stats() for h in hops], indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
