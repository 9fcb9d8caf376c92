"""JUnit XML of a review, for CI systems (GitLab, Jenkins, GitHub test reporters).

One ``<testcase>`` per submission: passed (empty), ``<failure>`` (not passed: a code
allowance is exceeded, with which code, speed and surface and by how much; or the
verdict is incomplete, with each provision that had no valid comparison and why) or
``<error>`` (the submission cannot be reviewed: the one-line reason). The common
JUnit schema (the Jenkins/Ant flavour) is followed: ``testsuites > testsuite >
testcase``; the review's notes (a hidden folder not searched, reports in the folder it did
not write) are the suite's ``<system-out>``. Every text is cleaned of the characters XML
1.0 forbids.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from .batch import Outcome, ReviewResult
from .batch.outcome import ERROR, INVALID
from .safeio import display_path, write_atomic, xml_text
from .verdicts import Verdict

SUITE = "vbicheck review"

_clean = xml_text  # the name of the earlier module


def _seconds(x: float) -> str:
    return f"{max(0.0, x):.3f}"


def _testcase(o: Outcome, with_time: bool) -> ET.Element:
    tc = ET.Element("testcase", {"classname": "vbicheck.review", "name": xml_text(o.name),
                                 "file": xml_text(display_path(o.submission.path))})
    if with_time:
        tc.set("time", _seconds(o.seconds))
    props = ET.SubElement(tc, "properties")
    values = {"verdict": str(o.verdict), "title": o.title, "case_sha256": o.case_sha256}
    if o.governing is not None:
        values.update(governing_check=o.governing.code, governing_daf=f"{o.governing.daf:.4f}",
                      governing_margin=f"{o.governing.margin:+.4f}")
    elif o.max_daf is not None:
        # the governing DAF as the JSON, CSV and table give it (valid rows only: a row with
        # lift-off never governs), beside the largest of every row
        if o.governing_daf is not None:
            values["governing_daf"] = f"{o.governing_daf:.4f}"
        values["max_daf"] = f"{o.max_daf:.4f}"
    for k, v in values.items():
        if v:
            ET.SubElement(props, "property", {"name": k, "value": xml_text(v)})
    if o.status == Verdict.FAIL:
        el = ET.SubElement(tc, "failure", {"message": xml_text(o.message), "type": "exceeded"})
        lines = [f"{len(o.exceeded)} of {o.n_checks} checks exceeded:"]
        for c in o.exceeded:
            lines.append(f"  {c.describe()}  [{c.citation}]")
        el.text = xml_text("\n".join(lines) + "\n")
    elif o.status == Verdict.INCOMPLETE:
        el = ET.SubElement(tc, "failure", {"message": xml_text(o.message),
                                           "type": "incomplete"})
        el.text = xml_text("not passed: not every requested comparison with a code allowance "
                           "was made and decided:\n"
                           + "".join(f"  {r}\n" for r in o.reasons))
    elif o.status == ERROR:
        el = ET.SubElement(tc, "error", {"message": xml_text(o.message),
                                         "type": o.error_type or "error"})
        el.text = xml_text(o.traceback or o.message)
    if o.warnings:
        out = ET.SubElement(tc, "system-out")
        out.text = xml_text("\n".join(f"warning: {w}" for w in o.warnings) + "\n")
    return tc


def junit_xml(result: ReviewResult, *, with_time: bool = True) -> str:
    """The review as JUnit XML text (UTF-8). ``with_time=False`` leaves out the timings,
    so that the text depends on the inputs only. Failures count failed and incomplete
    submissions; errors the invalid ones."""
    n = len(result.outcomes)
    counts = {"tests": str(n),
              "failures": str(result.count(Verdict.FAIL) + result.count(Verdict.INCOMPLETE)),
              "errors": str(result.count(INVALID)), "skipped": "0"}
    root = ET.Element("testsuites", {"name": SUITE, **counts})
    suite = ET.SubElement(root, "testsuite", {"name": SUITE, **counts})
    if with_time:  # the review's wall time (its workers run cases side by side)
        total = _seconds(result.seconds or sum(o.seconds for o in result.outcomes))
        root.set("time", total)
        suite.set("time", total)
    for o in result.outcomes:
        suite.append(_testcase(o, with_time))
    if result.notes:  # what the review says of the run as a whole (ReviewResult.notes)
        out = ET.SubElement(suite, "system-out")
        out.text = xml_text("\n".join(f"warning: {n}" for n in result.notes) + "\n")
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def write_junit(result: ReviewResult, path: str | Path, *, with_time: bool = True,
                label: str = "JUnit file") -> Path:
    """Write :func:`junit_xml` to ``path`` (through a temporary file and a rename)."""
    return write_atomic(path, junit_xml(result, with_time=with_time), label)
