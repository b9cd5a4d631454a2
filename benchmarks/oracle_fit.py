"""How well ``colourgym oracle-fit`` recovers a known simulated person from their answers.

    python benchmarks/oracle_fit.py
    python benchmarks/oracle_fit.py --seeds 3,4,5,6,7 --answers 900

For each seed, the persona below answers ``--answers`` colours drawn uniformly in sRGB (its
answers written as the teaching station records them: a CSV of ``R,G,B,label``, ``?`` for
"not sure"); ``colourgym oracle-fit`` fits a persona on three quarters of them. The table
gives each fitted trait's error, the mean centre shift's error per axis, the RMS error of
every term's shift, and how often the fitted person's slip-free names of 4000 fresh colours
differ from the true person's, beside the survey's average namer (the baseline).
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import os
import platform
import tempfile
import time
from pathlib import Path

import numpy as np

from colourgym.cli import main
from colourgym.names import BASIC_TERMS
from colourgym.oracle import Persona, SimulatedPerson, load_persona, perceive_colours

#: The known person: every centre moved by one (L, a, b) offset, slips, noise, abstentions.
SHIFT = np.tile([1.0, 4.0, -3.0], (len(BASIC_TERMS), 1))
TRUE = Persona(lapse=0.03, noise=3.0, abstain_margin=0.1, modifier_rate=0.2,
               centre_shift=tuple(map(tuple, SHIFT)))  # fmt: skip


def write_answers(path: Path, n: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    rgb = np.round(rng.random((n, 3)) * 255.0, 2)
    person = SimulatedPerson.from_persona(TRUE)
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["R", "G", "B", "label"])
        for row, lab in zip(rgb, perceive_colours(rgb / 255.0), strict=True):
            answer = person.respond(lab, rng)
            out.writerow([*row, "?" if answer.abstained else answer.text])


def main_(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", default="3,4,5,6,7", help="answer sets, comma-separated")
    parser.add_argument("--answers", type=int, default=900, help="answers per set")
    args = parser.parse_args(argv)
    lab = perceive_colours(np.random.default_rng(11).random((4000, 3)))
    truth = SimulatedPerson.from_persona(TRUE).names_of(lab)
    plain = np.mean([a != b for a, b in zip(SimulatedPerson().names_of(lab), truth, strict=True)])
    print("| answer set | lapse | noise | abstain_margin | mean shift (L, a, b) "
          "| each term's shift, RMS | names unlike the true person's | CPU s |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        for seed in (int(s) for s in args.seeds.split(",")):
            answers, persona = Path(tmp) / "answers.csv", Path(tmp) / "persona.json"
            write_answers(answers, args.answers, seed)
            cpu = time.process_time()
            with contextlib.redirect_stdout(io.StringIO()) as out:
                assert main(["oracle-fit", "--answers", str(answers), "--out", str(persona),
                             "--json"]) == 0  # fmt: skip
            cpu = time.process_time() - cpu
            json.loads(out.getvalue())
            got = load_persona(persona)[0]
            shift = np.asarray(got.centre_shift)
            mean = shift.mean(axis=0) - SHIFT.mean(axis=0)
            names = SimulatedPerson.from_persona(got).names_of(lab)
            miss = np.mean([a != b for a, b in zip(names, truth, strict=True)])
            print(
                f"| {seed} | {got.lapse - TRUE.lapse:+.3f} | {got.noise - TRUE.noise:+.2f} "
                f"| {got.abstain_margin - TRUE.abstain_margin:+.3f} "
                f"| ({mean[0]:+.2f}, {mean[1]:+.2f}, {mean[2]:+.2f}) "
                f"| {np.sqrt(((shift - SHIFT) ** 2).mean()):.2f} "
                f"| {100 * miss:.1f} % (survey average: {100 * plain:.1f} %) | {cpu:.1f} |"
            )
    print(f"\n{platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"load {load:.1f} at the start")  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main_())
