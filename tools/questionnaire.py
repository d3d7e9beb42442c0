#!/usr/bin/python3
"""Post-trial questionnaire in the terminal: NASA-TLX (6 ratings, 15 pairs in an order
randomised from --seed) and the attention-allocation VAS; writes the answers as JSON.

  tools/questionnaire.py --out RUN/questionnaire/p3_CC.json --seed 3 --participant 3 --mode CC

Works with piped stdin (one answer per line). Exit status: 0 written, 1 input ended
early (nothing written), 2 usage error or the output file exists (without --force).
"""

import argparse
import json
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "analysis"))

from cohelm_analysis import questionnaire  # noqa: E402


class RawStdin:
    """stdin read one byte at a time: a piped input then stays for whoever reads next (the
    live study asks the next trial's questions from the same pipe after this process)."""

    def readline(self) -> str:
        buf = b""
        while True:
            c = os.read(0, 1)
            if not c or c == b"\n":
                return (buf + c).decode(errors="replace")
            buf += c


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True, help="JSON file to write")
    ap.add_argument("--seed", type=int, required=True,
                    help="seed of the pair order (stored in the file; e.g. the trial seed)")
    ap.add_argument("--participant", type=int, default=None, help="participant number (stored in the file)")
    ap.add_argument("--mode", choices=("MC", "CC"), default=None,
                    help="condition just run (stored in the file)")
    ap.add_argument("--force", action="store_true", help="overwrite --out if it exists")
    args = ap.parse_args(argv)
    if args.out.exists() and not args.force:
        print(f"questionnaire: error: {args.out} exists; pass --force to overwrite", file=sys.stderr)
        return 2
    try:
        result = questionnaire.run_questionnaire(RawStdin(), sys.stdout, args.seed, args.participant,
                                                 args.mode)
    except questionnaire.QuestionnaireAborted as e:
        print(f"questionnaire: error: {e}; nothing written", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("\nquestionnaire: interrupted; nothing written", file=sys.stderr)
        return 1
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_name(args.out.name + ".tmp")
    tmp.write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    tmp.replace(args.out)  # never leave a half-written answers file
    print(f"questionnaire: wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
