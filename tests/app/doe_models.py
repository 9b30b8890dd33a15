"""Shared pieces of the DOE tests: the small ATR 72-like model, the 3x3 grid and a forced bad point."""

from tests.coupling.coupled_models import small_definition
from aeroelastic_components.app.doe_driver import full_factorial

GRID_CANTS = (0.0, 30.0, 60.0)       # deg
GRID_TWISTS = (-3.0, 0.0, 3.0)       # deg
BAD_DESIGN = (10.0, 60.0)            # winglet twist 60 deg > the geometry's 45 deg limit: ValueError
BAD_POSITION = 4                     # in the middle of the list: the cases after it must still succeed


def doe_definition():
    """The coupled tests' small model (4 x 12 + 4 x 4 boxes, 24 + 6 beam elements), linear coupling."""
    return small_definition()


def grid_with_bad_point():
    """The 3x3 full-factorial grid with the bad design inserted at BAD_POSITION (10 designs)."""
    designs = full_factorial(GRID_CANTS, GRID_TWISTS)
    designs.insert(BAD_POSITION, BAD_DESIGN)
    return designs
