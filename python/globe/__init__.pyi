# Type stub of the globe package (the compiled globe._core re-exported). Defaults are the
# library's; tests/python/test_package.py checks that they match the compiled signatures.
import os
from typing import Any, Callable, Iterator, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
DOMAINS: Tuple[str, ...]
MAPS: Tuple[str, ...]

Progress = Callable[[str, float], Optional[bool]]
PathLike = Union[str, "os.PathLike[str]"]
MeshLike = Union["Mesh", Tuple[npt.ArrayLike, npt.ArrayLike], PathLike, npt.ArrayLike]

class Cancelled(RuntimeError): ...

class Mesh:
    def __init__(self, V: npt.ArrayLike, F: npt.ArrayLike, *, normals: Optional[npt.ArrayLike] = None,
                 colors: Optional[npt.ArrayLike] = None, texcoords: Optional[npt.ArrayLike] = None,
                 name: str = "") -> None: ...
    @property
    def V(self) -> npt.NDArray[np.float64]: ...
    @property
    def F(self) -> npt.NDArray[np.int32]: ...
    @property
    def normals(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def colors(self) -> Optional[npt.NDArray[np.float32]]: ...
    @property
    def texcoords(self) -> Optional[npt.NDArray[np.float64]]: ...
    @property
    def hole_faces(self) -> Optional[npt.NDArray[np.uint8]]: ...
    @property
    def name(self) -> str: ...
    @property
    def n_vertices(self) -> int: ...
    @property
    def n_faces(self) -> int: ...
    @property
    def read_report(self) -> Optional[dict]: ...
    @property
    def vertex_properties(self) -> dict: ...
    def __iter__(self) -> Iterator[np.ndarray]: ...

class MeshInfo:
    vertices: int
    referenced_vertices: int
    faces: int
    edges: int
    components: int
    component_sizes: list
    boundary_edges: int
    boundary_loops: int
    boundary_loop_lengths: list
    non_manifold_edges: int
    non_manifold_vertices: int
    non_manifold_vertex_ids: list
    duplicate_faces: int
    degenerate_faces: int
    repeated_index_faces: int
    zero_area_faces: int
    unreferenced_vertices: int
    coincident_vertices: int
    consistently_oriented: bool
    euler_characteristic: int
    genus: Optional[int]
    bbox_diagonal: float
    area: float
    min_angle_deg: float
    faces_min_angle_below_1deg: int
    signed_volume: float
    seconds: float
    closed_genus0: bool
    report: dict[str, Any]  # the CLI's `globe info --json`

class Parametrization:
    mesh: Mesh
    sphere_points: npt.NDArray[np.float64]
    stretch_efficiency: float
    rms_stretch: float
    linf_stretch: float
    flipped_triangles: int
    spherical_area: float
    converged: bool
    threads: int
    seconds: float
    report: Optional[dict]

class Morph:
    positions: npt.NDArray[np.float64]  # (k, #V, 3)
    colors: Optional[npt.NDArray[np.float32]]  # (k, #V, 3)
    F: npt.NDArray[np.int32]
    sphere_points: list[npt.NDArray[np.float64]]
    feature_targets: Optional[npt.NDArray[np.float64]]
    names: list[str]
    n_models: int
    domain: str
    n: int
    files: list[str]
    report: dict[str, Any]  # the CLI's `globe morph --json`
    def mesh(self, t: Union[float, Sequence[float]]) -> Mesh: ...

class Alignment:
    rotation: Tuple[float, float, float, float]
    surface_rotation: Tuple[float, float, float, float]
    residual: float
    residual_identity: float
    residual_search: float
    evaluations: int
    iterations: int
    seconds: float
    sphere_points: npt.NDArray[np.float64]

class GeometryImage:
    domain: str
    n: int
    split: str
    shape: Tuple[int, ...]
    positions: npt.NDArray[np.float32]
    normals: Optional[npt.NDArray[np.float32]]
    colors: Optional[npt.NDArray[np.float32]]
    texcoords: Optional[npt.NDArray[np.float32]]
    mask: npt.NDArray[np.bool_]
    sphere_points: Optional[npt.NDArray[np.float64]]
    stretch_efficiency_dm: Optional[float]
    stretch_efficiency_ds: Optional[float]
    psnr_db: Optional[float]
    hausdorff: Optional[float]
    invalid_samples: int
    seconds: float
    report: Optional[dict]
    def mesh(self) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int32]]: ...
    def save(self, dir: PathLike) -> None: ...

class CompareResult:
    rms_a_to_b: float
    rms_b_to_a: float
    rms_symmetric: float
    hausdorff: float
    hausdorff_a_to_b: float
    hausdorff_b_to_a: float
    mean_a_to_b: float
    mean_b_to_a: float
    bbox_diagonal: float
    psnr_db: float
    samples: int
    seconds: float
    report: dict[str, Any]  # the CLI's `globe compare --json`

class Domain:
    domain: str
    n: int
    map: str
    efficiency: float
    points: npt.NDArray[np.float64]
    sphere_points: npt.NDArray[np.float64]
    triangles: npt.NDArray[np.int32]
    def mesh(self) -> Tuple[npt.NDArray[np.float64], npt.NDArray[np.int32]]: ...

def read_mesh(path: PathLike, *, weld_stl: bool = True, read_attributes: bool = True,
              max_elements: int = 1073741824) -> Mesh: ...
def write_mesh(path: PathLike, mesh: MeshLike, F: Optional[npt.ArrayLike] = None, *,
               binary: bool = False, write_attributes: bool = True, precision: int = 17,
               vertex_properties: Optional[dict] = None) -> None: ...
def info(mesh: MeshLike, F: Optional[npt.ArrayLike] = None) -> MeshInfo: ...
def parametrize(mesh: MeshLike, F: Optional[npt.ArrayLike] = None, *, effort: int = 2,
                reproducible: bool = False, threads: int = 0, seed: int = 1,
                method: str = "newton", integration: str = "exact",
                largest_component: bool = False, repair_degenerate: bool = False,
                hole_weight: float = 0.03, pin: Optional[Union[str, "os.PathLike[str]"]] = None,
                progress: Optional[Progress] = None) -> Parametrization: ...
def remesh(mesh: MeshLike, F: Optional[npt.ArrayLike] = None, *,
           sphere_points: Optional[npt.ArrayLike] = None, domain: str = "octa", n: int = 0,
           map: str = "optimized", split: str = "center", metrics: bool = True,
           samples: int = 500000, seed: int = 1, optimize_orientation: bool = True,
           orient_starts: int = 1, modulate_metric: bool = False, effort: int = 2,
           reproducible: bool = False, threads: int = 0, largest_component: bool = False,
           repair_degenerate: bool = False, hole_weight: float = 0.03,
           progress: Optional[Progress] = None) -> GeometryImage: ...
def read_geometry_image(dir: PathLike) -> GeometryImage: ...
def lod(image: GeometryImage) -> list[GeometryImage]: ...
def compare(a: MeshLike, b: MeshLike, *, samples: int = 1000000, seed: int = 1,
            progress: Optional[Progress] = None) -> CompareResult: ...
def domain(domain: str, *, n: int = 64, map: str = "optimized", cube_split: int = 4) -> Domain: ...
def morph(models: Sequence[Union[MeshLike, PathLike]], *, domain: str = "octa", n: int = 64,
          frames: int = 30, align: Union[str, Sequence[Sequence[float]]] = "auto",
          features: Optional[Sequence[Union[PathLike, Sequence[Any]]]] = None,
          normalize: bool = True, optimize_orientation: bool = True, effort: int = 2,
          threads: int = 0, strip: int = 6, strip_size: int = 320,
          output: Optional[PathLike] = None, progress: Optional[Progress] = None) -> Morph: ...
def align(a: Union[Parametrization, Tuple[MeshLike, npt.ArrayLike]],
          b: Union[Parametrization, Tuple[MeshLike, npt.ArrayLike]], *,
          rotate_surfaces: bool = True, samples: int = 4096, search_samples: int = 256,
          search_rotations: int = 4096, candidates: int = 4, max_iterations: int = 60,
          progress: Optional[Progress] = None) -> Alignment: ...
