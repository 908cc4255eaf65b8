"""Are two reports of the same run folder the same? For changes to the report's code that must not
change its content (issue 12's report pass).

    python tools/same_report.py RUN_A RUN_B

RUN_A and RUN_B are run folders (``<out>/<run-id>``) written from the same cases, e.g. two copies
of one finished run, each resumed (``gnbverify run ... --resume``) by a different version of the
code from the same working directory and the same ``--out`` path (the session's command and cwd
are in the files). Compared:

* ``traceability.csv``, ``cases.csv``, ``cases.jsonl``, ``junit.xml``, ``lifetime.csv``,
  ``sensitivity.csv``, ``results.json``, ``run.json``: byte for byte, after masking what each
  session writes of its own: its start time (``started_utc``), its wall time (``wall_time_s``, the
  JUnit suite's ``time``), the life's propagation time (``propagation_s``) and the code's commit
  (``git_commit``, the one thing meant to differ);
* ``traceability.html``: byte for byte with the same masks and every embedded PNG replaced by a
  placeholder; then the PNGs one by one, decoded: the same size and the same pixels (the number of
  differing pixels is printed; 0 means the image is identical as shown).

Exit 0 when everything is the same, 1 otherwise (each difference printed).
"""

from __future__ import annotations

import base64
import io
import re
import sys
from pathlib import Path

import numpy as np
from PIL import Image

FILES = ("traceability.csv", "cases.csv", "cases.jsonl", "junit.xml", "lifetime.csv", "sensitivity.csv",
         "results.json", "run.json")
MASKS = (
    (re.compile(rb'"started_utc": "[^"]*"'), b'"started_utc": "-"'),
    (re.compile(rb'"wall_time_s": [-0-9.e+]+'), b'"wall_time_s": -'),
    (re.compile(rb'"git_commit": (null|"[^"]*")'), b'"git_commit": -'),
    (re.compile(rb'"propagation_s": [-0-9.e+]+'), b'"propagation_s": -'),
    (re.compile(rb'(<testsuite [^>]*) time="[^"]*"'), rb'\1 time="-"'),
    (re.compile(rb"<th>wall_time_s</th><td><code>[^<]*</code>"), b"<th>wall_time_s</th><td><code>-</code>"),
    (re.compile(rb"activity; [0-9.e+-]+ s for the propagations"), b"activity; - s for the propagations"),
)
PNG = re.compile(rb"data:image/png;base64,([A-Za-z0-9+/=]+)")


def _masked(data: bytes) -> bytes:
    for pattern, repl in MASKS:
        data = pattern.sub(repl, data)
    return data


def _pixels(b64: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(base64.b64decode(b64))).convert("RGBA"))


def compare(a: Path, b: Path) -> list[str]:
    """The differences between the reports in run folders ``a`` and ``b`` (empty: the same)."""
    problems = []
    for name in FILES:
        fa, fb = a / name, b / name
        if fa.exists() != fb.exists():
            problems.append(f"{name}: only in {a if fa.exists() else b}")
        elif fa.exists() and _masked(fa.read_bytes()) != _masked(fb.read_bytes()):
            problems.append(f"{name}: differs")
    ha, hb = (a / "traceability.html").read_bytes(), (b / "traceability.html").read_bytes()
    pa, pb = PNG.findall(ha), PNG.findall(hb)
    if _masked(PNG.sub(b"data:image/png;base64,-", ha)) != _masked(PNG.sub(b"data:image/png;base64,-", hb)):
        problems.append("traceability.html: differs outside its PNGs")
    if len(pa) != len(pb):
        problems.append(f"traceability.html: {len(pa)} PNGs against {len(pb)}")
    same_bytes = 0
    for k, (x, y) in enumerate(zip(pa, pb)):
        if x == y:
            same_bytes += 1
            continue
        ia, ib = _pixels(x), _pixels(y)
        if ia.shape != ib.shape:
            problems.append(f"PNG {k}: size {ia.shape[1]}x{ia.shape[0]} against {ib.shape[1]}x{ib.shape[0]}")
        elif (n := int(np.any(ia != ib, axis=-1).sum())):
            problems.append(f"PNG {k}: {n} of {ia.shape[0] * ia.shape[1]} pixels differ")
    print(f"{len(pa)} PNGs, {same_bytes} byte-identical, the others compared by pixels")
    return problems


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        return 2
    problems = compare(Path(argv[0]), Path(argv[1]))
    for p in problems:
        print(p)
    print("the same report" if not problems else f"{len(problems)} difference(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
