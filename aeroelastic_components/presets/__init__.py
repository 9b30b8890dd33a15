"""Presets: the reference paper's ATR 72 wing + folding winglet (atr72_seed.json),
meshes and beam sections."""
from .atr72 import (BOX_MESHES, ELEMENT_SIZES_M, BoxMesh, WingBoxParameters, atr72_folding_wing,
                    atr72_wing, atr72_winglet, load_seed, paper_sections, wingbox_parameters)

__all__ = ["BOX_MESHES", "ELEMENT_SIZES_M", "BoxMesh", "WingBoxParameters", "atr72_folding_wing",
           "atr72_wing", "atr72_winglet", "load_seed", "paper_sections", "wingbox_parameters"]
