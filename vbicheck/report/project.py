"""Document control and sign-off of the report (pure).

The case's optional ``[project]`` table (``case.project``: project, structure,
client, document_number, revision, prepared_by, checked_by, approved_by,
date; every field a string, empty when not given) fills the document-control
block on page 1 and the names of the sign-off block. A field not given stays a
blank line to be filled in by hand: nothing is invented.
"""

from __future__ import annotations

from typing import Any

#: (field of ``case.project``, label) of the document-control block, in order.
CONTROL_FIELDS = (
    ("project", "project"),
    ("structure", "structure"),
    ("client", "client"),
    ("document_number", "document number"),
    ("revision", "revision"),
    ("date", "date of issue"),
)

#: (role, field with the name) of the sign-off block, in order.
SIGNOFF_ROLES = (("prepared", "prepared_by"), ("checked", "checked_by"),
                 ("approved", "approved_by"))


def _field(project: Any, name: str) -> str:
    value = getattr(project, name, "") if project is not None else ""
    return " ".join(str(value).split()) if value else ""


def document_control(case: Any, *, report_date: str) -> dict[str, Any]:
    """The document-control rows and the sign-off lines of a case.

    Parameters
    ----------
    case : Case
        The validated case; ``case.project`` may be absent (older cases) or empty.
    report_date : str
        The date printed on the report (``YYYY-MM-DD``), shown beside the issue date.

    Returns
    -------
    dict
        ``rows``: label, value ("" when not given) and ``given``; ``signoff``: role, name
        ("" when not given), date ("" to be filled in by hand); ``any_given``.
    """
    project = getattr(case, "project", None)
    rows = [{"field": f, "label": label, "value": _field(project, f),
             "given": bool(_field(project, f))} for f, label in CONTROL_FIELDS]
    issue = _field(project, "date")
    signoff = [{"role": role, "name": _field(project, name),
                "date": issue if role == "prepared" else ""}
               for role, name in SIGNOFF_ROLES]
    return {
        "rows": rows,
        "signoff": signoff,
        "any_given": any(r["given"] for r in rows) or any(s["name"] for s in signoff),
        "report_date": report_date,
    }


__all__ = ["CONTROL_FIELDS", "SIGNOFF_ROLES", "document_control"]
