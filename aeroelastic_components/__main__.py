"""``python -m aeroelastic_components`` runs the ``aeroelastic`` command line."""
import sys

from aeroelastic_components.app.cli import main

sys.exit(main())
