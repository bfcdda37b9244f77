"""ipywidgets front ends: they only wire :mod:`scara_lib` planning to
:mod:`scara_lib.plotting`; no planning or drawing code lives here.
"""
