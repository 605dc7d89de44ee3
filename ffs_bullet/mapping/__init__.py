"""The robot's line map from laser scans (paper 2.1.2): L_k, S_k, B_k and their cells.

Pure numpy and shapely; never touches physics.
"""

from .cells import cell_centres, cell_ids, cell_indices
from .config import MappingConfig
from .linemap import LineMap
from .raycast import synthetic_scan
from .visibility import crossing_counts, segment_crossings, visible

__all__ = ["LineMap", "MappingConfig", "cell_centres", "cell_ids", "cell_indices", "crossing_counts",
           "segment_crossings", "synthetic_scan", "visible"]
