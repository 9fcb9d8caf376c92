"""The design-check report (HTML and PDF) and the figures of vbicheck."""
