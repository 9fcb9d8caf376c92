"""Numerical core of vbicheck: numpy and scipy only, SI units throughout.

No CLI, template, PDF or plotting library is imported from here (a test checks).
"""
