"""The post-trial questionnaire: NASA-TLX (six ratings, fifteen pairs) and the paper's
attention-allocation VAS, asked on a text stream.

``run_questionnaire`` takes the input and output streams as arguments so that the CLI
(tools/questionnaire.py) passes stdin/stdout and the tests pass StringIO. A bad answer is
answered with a message saying what is accepted and the question is asked again; the end
of the input before the last answer raises ``QuestionnaireAborted``.

The pair order, and which member of a pair is shown first, come from ``random.Random(seed)``:
randomised against order effects, reproducible from the seed stored in the result.
"""

from __future__ import annotations

import math
import random
from typing import TextIO

from . import tlx

VAS_ANCHOR_0 = "path-following task"
VAS_ANCHOR_100 = "objects recognition task"
RESULT_FORMAT = "cohelm-questionnaire-1"


class QuestionnaireAborted(RuntimeError):
    """The input ended before every question was answered."""


def _ask(inp: TextIO, out: TextIO, prompt: str, parse, what: str):
    """Print ``prompt``, read one line, return ``parse(line)``; on ValueError print why and
    ask again."""
    while True:
        out.write(prompt)
        out.flush()
        line = inp.readline()
        if line == "":
            out.write("\n")
            raise QuestionnaireAborted(f"input ended before the answer to: {what}")
        try:
            return parse(line.strip())
        except ValueError as e:
            out.write(f"  Not accepted: {e}. Please answer again.\n")


def parse_scale(text: str) -> float:
    """A number 0..100 (decimals allowed)."""
    if text == "":
        raise ValueError("empty answer; type a number from 0 to 100")
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"'{text}' is not a number; type a number from 0 to 100") from None
    if not math.isfinite(v) or not 0.0 <= v <= 100.0:
        raise ValueError(f"{text} is outside 0..100")
    return v


def _parse_pair_choice(shown: tuple[str, str]):
    titles = {tlx.SUBSCALE_TEXT[k][0].lower(): k for k in shown}

    def parse(text: str) -> str:
        t = text.lower()
        if t == "1":
            return shown[0]
        if t == "2":
            return shown[1]
        if t in shown:
            return t
        if t in titles:
            return titles[t]
        raise ValueError(f"'{text}' is not 1 or 2")

    return parse


def pair_order(seed: int) -> list[tuple[str, str]]:
    """The 15 pairs in the order and orientation asked for this seed."""
    rng = random.Random(seed)
    pairs = [p if rng.random() < 0.5 else (p[1], p[0]) for p in tlx.PAIRS]
    rng.shuffle(pairs)
    return pairs


def run_questionnaire(inp: TextIO, out: TextIO, seed: int, participant: int | None = None,
                      mode: str | None = None) -> dict:
    """Ask all questions; return the result dict (ratings, pairs, weights, WWL, VAS)."""
    head = "Post-trial questionnaire"
    if participant is not None or mode is not None:
        head += f" (participant {participant if participant is not None else '?'}, "
        head += f"condition {mode if mode is not None else '?'})"
    out.write(f"{head}\n\nPart 1 of 3: rate each scale from 0 to 100.\n")

    ratings: dict[str, float] = {}
    for i, key in enumerate(tlx.SUBSCALES, 1):
        title, question, lo, hi = tlx.SUBSCALE_TEXT[key]
        prompt = f"\n{i}/6 {title}: {question}\n  0 = {lo}, 100 = {hi}. Your rating (0-100): "
        ratings[key] = _ask(inp, out, prompt, parse_scale, title)

    out.write(f"\nPart 2 of 3: for each of the {tlx.N_PAIRS} pairs, which contributed more "
              "to the workload of this trial?\n")
    answers = []
    for i, shown in enumerate(pair_order(seed), 1):
        t0, t1 = tlx.SUBSCALE_TEXT[shown[0]][0], tlx.SUBSCALE_TEXT[shown[1]][0]
        prompt = f"\nPair {i}/{tlx.N_PAIRS}:  1) {t0}   2) {t1}\n  Answer 1 or 2: "
        chosen = _ask(inp, out, prompt, _parse_pair_choice(shown), f"pair {t0} / {t1}")
        answers.append({"shown": list(shown), "chosen": chosen})

    out.write("\nPart 3 of 3: Which task did you pay attention to?\n")
    prompt = (f"  0 = {VAS_ANCHOR_0}, 100 = {VAS_ANCHOR_100}, 50 = both equally.\n"
              "  Your answer (0-100): ")
    vas = _ask(inp, out, prompt, parse_scale, "attention allocation")

    weights = tlx.weights_from_choices([(a["shown"][0], a["shown"][1], a["chosen"]) for a in answers])
    wwl = tlx.weighted_workload(ratings, weights)
    result = {
        "format": RESULT_FORMAT,
        "participant": participant,
        "mode": mode,
        "seed": seed,
        "ratings": ratings,
        "pairs": answers,
        "weights": weights,
        "tlx_wwl": wwl,
        "tlx_raw": tlx.raw_tlx(ratings),
        "vas_attention": vas,
        "vas_anchors": {"0": VAS_ANCHOR_0, "100": VAS_ANCHOR_100},
        # The same names as the optional trials.csv columns, ready to merge.
        "trial_columns": {"tlx_wwl": wwl, **{f"tlx_{k}": ratings[k] for k in tlx.SUBSCALES},
                          "vas_attention": vas},
    }
    out.write(f"\nThank you. Weighted workload (WWL) = {wwl:.1f}\n")
    return result
