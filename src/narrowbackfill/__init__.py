"""Active earth pressure on retaining walls with a narrow backfill (Yang & Deng 2019), reproduced.

Kept import-light: the DEM helpers in narrowbackfill.dem are imported by scripts that run in
Debian's python3 next to YADE, where only numpy is available.
"""

__version__ = "0.2.0"
