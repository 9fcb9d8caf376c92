"""The hostile suite: what a hostile submitter or an unlucky CI runner does (issue 14)."""
