#!/usr/bin/python3
"""Analyse a trial run folder: RUN/report.md, RUN/stats.json and RUN/figures/*.png.

  tools/analyze.py RUN                  full analysis
  tools/analyze.py RUN --summary-only   per-trial table on stdout, nothing written

Exit status: 0 done, 2 missing or garbled input (one message on stderr naming the file).
"""

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "analysis"))

from cohelm_analysis import io as runio  # noqa: E402
from cohelm_analysis import report  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, help="run folder with trials.csv, scenario.json, timeseries/")
    ap.add_argument("--summary-only", action="store_true",
                    help="print the per-trial summary table (only trials.csv is read) and exit")
    ap.add_argument("--alpha", type=float, default=0.05, help="significance level (default 0.05)")
    ap.add_argument("--normality-on", choices=("conditions", "differences"), default="conditions",
                    help="Shapiro-Wilk on each condition (paper, default) or on the paired differences")
    ap.add_argument("--include-incomplete", action="store_true",
                    help="pair trials that did not reach the goal too (default: left out)")
    ap.add_argument("--participant", type=int, default=None,
                    help="participant whose trajectory and errors are plotted (default: first paired)")
    args = ap.parse_args(argv)
    if not 0.0 < args.alpha < 0.5:
        ap.error(f"--alpha must be in (0, 0.5), got {args.alpha}")
    try:
        if args.summary_only:
            sys.stdout.write(report.summary_table(runio.read_trials(args.run / "trials.csv")))
            return 0
        opts = report.Options(alpha=args.alpha, normality_on=args.normality_on,
                              include_incomplete=args.include_incomplete, participant=args.participant)
        written = report.write_report(args.run, opts)
    except runio.InputError as e:
        print(f"analyze: error: {e}", file=sys.stderr)
        return 2
    print(f"analyze: wrote {written['report']} and {written['stats']} "
          f"({sum(1 for k in written if k.startswith('figure:'))} figures)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
