"""The twin-fluid atomizer of the paper (Fig. 1 and 5), apart from the solver: its geometry
and particle layout (geometry.py), the derived numbers of a case (numbers.py, Eq. 2 and 17)
and the case table A-E with its scales (cases.py, cases.yaml).

Nothing here imports numba, so that `jetsph info` and the domain figure stay light; the
scene that turns a layout into SPH particles and models is scenes/atomizer.py.
"""
