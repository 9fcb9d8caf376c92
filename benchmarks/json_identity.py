"""Compare the JSON results of every example and test case with a stored baseline.

    python benchmarks/json_identity.py            # compare with tests/baseline/*.json
    python benchmarks/json_identity.py --update   # rewrite the baseline (after a deliberate change)
    python benchmarks/json_identity.py --rtol 1e-4

Only what the baseline holds is compared (new keys are ignored), so a refactoring must keep
every baseline number identical (rtol 0, the default) and a numerical change must keep it
within ``--rtol``. Strings (verdicts, labels) are compared exactly unless ``--numbers-only``.
Exit 0 when everything matches, 1 otherwise (each difference printed).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = ROOT / "tests" / "baseline"
CASES = sorted((ROOT / "examples").glob("*.toml")) + sorted(
    p for d in ("good", "failing") for p in (ROOT / "tests" / "cases" / d).glob("*.toml")
)
VOLATILE = {"vbicheck_version", "timings"}


def _result_json(path: Path) -> dict:
    from vbicheck.case import load_case
    from vbicheck.workflow import run_case

    return run_case(load_case(path)).to_json_dict()


def _diff(base, new, where: str, rtol: float, numbers_only: bool, out: list[str]) -> None:
    if isinstance(base, dict):
        if not isinstance(new, dict):
            out.append(f"{where}: was an object, now {type(new).__name__}")
            return
        for k, v in base.items():
            if k in VOLATILE:
                continue
            if k not in new:
                out.append(f"{where}.{k}: missing")
                continue
            _diff(v, new[k], f"{where}.{k}", rtol, numbers_only, out)
    elif isinstance(base, list):
        if not isinstance(new, list) or len(new) != len(base):
            out.append(f"{where}: list length {len(base)} -> "
                       f"{len(new) if isinstance(new, list) else type(new).__name__}")
            return
        for i, (a, b) in enumerate(zip(base, new, strict=True)):
            _diff(a, b, f"{where}[{i}]", rtol, numbers_only, out)
    elif isinstance(base, bool) or base is None or isinstance(base, str):
        if numbers_only and not isinstance(base, bool):
            return
        if base != new:
            out.append(f"{where}: {base!r} -> {new!r}")
    elif isinstance(base, (int, float)):
        if not isinstance(new, (int, float)) or isinstance(new, bool):
            out.append(f"{where}: {base!r} -> {new!r}")
        elif not (base == new or math.isclose(base, new, rel_tol=rtol, abs_tol=0.0)):
            rel = abs(new - base) / max(abs(base), 1e-300)
            out.append(f"{where}: {base!r} -> {new!r} (rel {rel:.2e})")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--update", action="store_true", help="rewrite the baseline")
    ap.add_argument("--rtol", type=float, default=0.0, help="relative tolerance on numbers")
    ap.add_argument("--numbers-only", action="store_true", help="ignore strings (verdicts, labels)")
    args = ap.parse_args(argv)
    BASELINE.mkdir(parents=True, exist_ok=True)
    failures = 0
    for path in CASES:
        stem = path.stem.replace(" ", "_").replace("(", "").replace(")", "")
        target = BASELINE / f"{stem}.json"
        new = _result_json(path)
        if args.update:
            target.write_text(json.dumps(new, indent=1, sort_keys=True) + "\n", encoding="utf-8")
            print(f"wrote {target.relative_to(ROOT)}")
            continue
        if not target.exists():
            print(f"MISSING {target.relative_to(ROOT)} (run with --update to create it)")
            failures += 1
            continue
        base = json.loads(target.read_text(encoding="utf-8"))
        out: list[str] = []
        _diff(base, new, path.name, args.rtol, args.numbers_only, out)
        print(f"{'ok  ' if not out else 'DIFF'} {path.relative_to(ROOT)}"
              + (f" ({len(out)} differences)" if out else ""))
        for line in out[:8]:
            print("     " + line)
        failures += bool(out)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
