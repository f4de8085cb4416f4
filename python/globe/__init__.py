"""globe: spherical parametrization and remeshing (Praun & Hoppe, SIGGRAPH 2003) over numpy.

    import globe
    mesh = globe.read_mesh("data/spot.obj")          # or globe.Mesh(V, F), or a (V, F) pair
    image = globe.remesh(mesh, domain="octa", n=64)  # parametrize, then sample the sphere
    image.positions                                  # (65, 65, 3) float32 geometry image
    V, F = image.mesh()                              # the watertight remesh
    image.stretch_efficiency_dm, image.psnr_db        # Table 3's numbers

Every function takes its options as keyword arguments with the library's names and defaults,
releases the GIL while it works, accepts ``progress(stage, fraction)`` (return False to cancel:
globe.Cancelled) where the work is long, raises ValueError for input it cannot process (the
CLI's one-line messages) and OSError for files. Arrays returned are read-only views of the
library's memory. See docs/python.md.
"""

from ._core import (
    Alignment,
    Cancelled,
    CompareResult,
    Domain,
    GeometryImage,
    Mesh,
    MeshInfo,
    Morph,
    Parametrization,
    __version__,
    align,
    compare,
    domain,
    info,
    lod,
    morph,
    parametrize,
    read_geometry_image,
    read_mesh,
    remesh,
    write_mesh,
)

#: The remeshing domains (paper §4), as `domain=` accepts them.
DOMAINS = ("tetra", "octa", "cube", "flat-octa")
#: The D → S maps (paper §4.2, Table 2), as `map=` accepts them.
MAPS = ("optimized", "gnomonic", "2-slerp", "arvo-turk", "buss-fillmore", "area", "subdivision")

__all__ = [
    "Alignment",
    "Cancelled",
    "CompareResult",
    "DOMAINS",
    "Domain",
    "GeometryImage",
    "MAPS",
    "Mesh",
    "MeshInfo",
    "Morph",
    "Parametrization",
    "__version__",
    "align",
    "compare",
    "domain",
    "info",
    "lod",
    "morph",
    "parametrize",
    "read_geometry_image",
    "read_mesh",
    "remesh",
    "write_mesh",
]
