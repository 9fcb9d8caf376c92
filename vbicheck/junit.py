"""JUnit XML of a review, for CI systems (GitLab, Jenkins, GitHub test reporters).

One ``<testcase>`` per submission: passed (empty), ``<failure>`` (a code
allowance is exceeded: which code, speed and surface, by how much; every
exceeded check in the text) or ``<error>`` (the submission cannot be
reviewed: the one-line reason). The common JUnit schema (the Jenkins/Ant
flavour) is followed: ``testsuites > testsuite > testcase``.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from .batch import Outcome, ReviewResult
from .errors import InputError

SUITE = "vbicheck review"


def _clean(text: str) -> str:
    """Text without the control characters XML 1.0 forbids."""
    return "".join(ch for ch in text if ch in "\t\n\r" or ord(ch) >= 0x20)


def _seconds(x: float) -> str:
    return f"{max(0.0, x):.3f}"


def _testcase(o: Outcome, with_time: bool) -> ET.Element:
    tc = ET.Element("testcase", {"classname": "vbicheck.review", "name": _clean(o.name),
                                 "file": _clean(o.submission.path)})
    if with_time:
        tc.set("time", _seconds(o.seconds))
    props = ET.SubElement(tc, "properties")
    values = {"verdict": o.verdict, "title": o.title, "case_sha256": o.case_sha256}
    if o.governing is not None:
        values.update(governing_check=o.governing.code, governing_daf=f"{o.governing.daf:.4f}",
                      governing_margin=f"{o.governing.margin:+.4f}")
    elif o.max_daf is not None:
        values["max_daf"] = f"{o.max_daf:.4f}"
    for k, v in values.items():
        if v:
            ET.SubElement(props, "property", {"name": k, "value": _clean(str(v))})
    if o.status == "fail":
        el = ET.SubElement(tc, "failure", {"message": _clean(o.message), "type": "exceeded"})
        lines = [f"{len(o.exceeded)} of {o.n_checks} checks exceeded:"]
        for c in o.exceeded:
            lines.append(f"  {c.describe()}  [{c.citation}]")
        el.text = _clean("\n".join(lines) + "\n")
    elif o.status == "error":
        el = ET.SubElement(tc, "error", {"message": _clean(o.message),
                                         "type": o.error_type or "error"})
        el.text = _clean(o.traceback or o.message)
    if o.warnings:
        out = ET.SubElement(tc, "system-out")
        out.text = _clean("\n".join(f"warning: {w}" for w in o.warnings) + "\n")
    return tc


def junit_xml(result: ReviewResult, *, with_time: bool = True) -> str:
    """The review as JUnit XML text (UTF-8). ``with_time=False`` leaves out the timings,
    so that the text depends on the inputs only."""
    n = len(result.outcomes)
    counts = {"tests": str(n), "failures": str(result.count("fail")),
              "errors": str(result.count("invalid")), "skipped": "0"}
    root = ET.Element("testsuites", {"name": SUITE, **counts})
    suite = ET.SubElement(root, "testsuite", {"name": SUITE, **counts})
    if with_time:
        total = _seconds(sum(o.seconds for o in result.outcomes))
        root.set("time", total)
        suite.set("time", total)
    for o in result.outcomes:
        suite.append(_testcase(o, with_time))
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_junit(result: ReviewResult, path: str | Path, *, with_time: bool = True) -> Path:
    """Write :func:`junit_xml` to ``path``."""
    p = Path(path)
    try:
        p.write_text(junit_xml(result, with_time=with_time), encoding="utf-8")
    except OSError as exc:
        raise InputError(f"--junit {path}: cannot write the file ({exc.strerror})") from None
    return p
