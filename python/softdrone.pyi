"""Type stubs of the softdrone extension module (python/src/*.cpp).

Units are SI: lengths in m, angles in rad unless a name ends in _deg, forces in N, stiffness
in N/m, Young's modulus in Pa. Arrays are numpy float64 (positions, lengths) or int32
(node indices); shapes are given as (rows, cols). Bad input raises ValueError with the CLI's
message ("FILE: FIELD: MESSAGE"); a computation that could not finish raises RuntimeError;
Ctrl-C during a long call raises KeyboardInterrupt.
"""
from os import PathLike
from typing import Any, Callable, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, PathLike[str]]
_F64 = npt.NDArray[np.float64]
_I32 = npt.NDArray[np.int32]
_Vec = Union[_F64, list[float], tuple[float, ...]]


class JointCutout:
    """A wedge cutout across the palm side of a finger."""
    @property
    def position_m(self) -> float: ...
    @property
    def wedge_angle_rad(self) -> float: ...
    @property
    def depth_m(self) -> float: ...
    @property
    def opening_m(self) -> float: ...


class TendonRouting:
    """Tendon offsets and winch travel (m)."""
    @property
    def flexor_offset_m(self) -> float: ...
    @property
    def extensor_offset_m(self) -> float: ...
    @property
    def lateral_offset_m(self) -> float: ...
    @property
    def tip_inset_m(self) -> float: ...
    @property
    def rest_length_min_m(self) -> float: ...
    @property
    def rest_length_max_m(self) -> float: ...


class Design:
    """A finger design (design file) and the material of its FEM evaluations."""
    @staticmethod
    def load(path: _Path) -> Design:
        """Reads and validates a design file; ValueError names the file and field."""
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def length_m(self) -> float: ...
    @property
    def width_m(self) -> float: ...
    @property
    def thickness_m(self) -> float: ...
    @property
    def palm_width_m(self) -> float: ...
    @property
    def mount_angle_rad(self) -> float: ...
    @property
    def finger_edge_offset_m(self) -> float: ...
    @property
    def finger_count(self) -> int: ...
    @property
    def segment_ratios(self) -> _F64:
        """(4,): metacarpal, proximal, medial, distal."""
    @property
    def joints(self) -> list[JointCutout]:
        """The three joint cutouts, base to tip."""
    @property
    def tendons(self) -> TendonRouting: ...
    @property
    def youngs_modulus_pa(self) -> float: ...
    @property
    def poisson_ratio(self) -> float: ...
    @property
    def density_kg_m3(self) -> float: ...
    @property
    def metacarpal_length_m(self) -> float: ...
    @property
    def segment_lengths_m(self) -> _F64:
        """(4,) m: base to joint 1, joint 1 to 2, 2 to 3, 3 to tip."""
    @property
    def volume_m3(self) -> float: ...
    @property
    def fingertip_point_m(self) -> _F64:
        """(3,) m, finger frame."""
    def finger_placements(self) -> list[_F64]:
        """Gripper-from-finger transforms, (4, 4) each, finger_count of them."""
    def parameter(self, name: str) -> float:
        """A design parameter's value in its unit (see parameter_info)."""
    def parameters(self) -> dict[str, float]:
        """Every design parameter, {name: value}."""
    @staticmethod
    def parameter_info() -> list[dict[str, Any]]:
        """Every design parameter: name, unit, range, lo, hi, file_key."""
    def with_parameters(self, values: dict[str, float]) -> Design:
        """A validated copy with the values written (joints follow the ratios)."""
    def with_ratios(self, metacarpal: Optional[float] = None, proximal: Optional[float] = None,
                    medial: Optional[float] = None, distal: Optional[float] = None) -> Design:
        """A validated copy with the given segment ratios."""
    def save(self, path: _Path) -> None:
        """Writes the design file (atomically)."""


class Mesh:
    """One finger meshed in its finger frame."""
    @property
    def element_order(self) -> int: ...
    @property
    def nodes(self) -> _F64:
        """(N, 3) m, a read-only view of the mesh's array."""
    @property
    def tets(self) -> _I32:
        """(M, 4) or (M, 10) zero-based node indices, a read-only view."""
    @property
    def pins(self) -> _I32:
        """(P,) nodes on the mounting face (with their edge nodes for order 2)."""
    @property
    def fingertips(self) -> _I32:
        """(F,) fingertip node(s)."""
    @property
    def tendons(self) -> list[dict[str, Any]]:
        """Per tendon: side ('flexor'/'extensor'), lateral (0/1), nodes ((K,) int32)."""
    def quality(self) -> dict[str, float]:
        """nodes, tets, volume_m3, dihedral angles (deg), ... of the linear mesh."""


def mesh(design: Design, edge_length_m: float = 0.008, facet_distance_m: float = 0.0005,
         optimize: bool = True, sliver_bound_deg: float = 12.0,
         element_order: int = 1) -> Mesh:
    """Meshes one finger of DESIGN with CGAL (deterministic)."""


class Equilibrium:
    """One answer of Scene.solve; arrays are read-only views owned by this object."""
    @property
    def status(self) -> str:
        """converged, max_iterations, line_search_failed, factorization_failed,
        inverted_input, stalled, time_limit or cancelled."""
    @property
    def converged(self) -> bool: ...
    @property
    def model(self) -> str:
        """fem (the full model) or rom (a reduced answer)."""
    @property
    def rom(self) -> Optional[dict[str, Any]]:
        """A reduced answer's certificate report (file, modes, sampled_elements,
        certificate_residual, certificate_min_volume_ratio, extrapolated); None for fem."""
    @property
    def iterations(self) -> int: ...
    @property
    def residual(self) -> float:
        """|grad E| / load scale."""
    @property
    def load_scale_n(self) -> float: ...
    @property
    def factorizations(self) -> int: ...
    @property
    def continuation_steps(self) -> int: ...
    @property
    def solve_s(self) -> float: ...
    @property
    def positions(self) -> _F64:
        """(N, 3) m, deformed nodes, world frame, assembled over bodies."""
    @property
    def fingertips(self) -> _F64:
        """(F, 3) m."""
    @property
    def fingertip_nodes(self) -> _I32:
        """(F,) assembled node indices."""
    @property
    def tendon_tensions(self) -> _F64:
        """(T,) N, body 0's tendons first."""
    @property
    def rest_lengths(self) -> _F64:
        """(G,) m, as solved for."""
    def actuator_jacobian(self) -> _F64:
        """(3N, G) dY/dl, rows node-major (x0, y0, z0, x1, ...); the reduced model's for a
        reduced answer."""
    def save(self, path: _Path) -> None:
        """The HDF5 result file of `softdrone solve --out`."""


class Scene:
    """A scene file, meshed once, solved any number of times by the same solver."""
    @staticmethod
    def load(path: _Path) -> Scene: ...
    @staticmethod
    def from_dict(scene: dict[str, Any], base_dir: _Path = ".") -> Scene:
        """A scene from a dict with a scene file's keys (paths relative to base_dir)."""
    @property
    def num_bodies(self) -> int: ...
    @property
    def num_nodes(self) -> int: ...
    @property
    def num_groups(self) -> int: ...
    @property
    def body_offsets(self) -> list[int]: ...
    @property
    def rest_lengths(self) -> _F64:
        """(G,) m, the scene file's."""
    @property
    def body_acceleration(self) -> _F64:
        """(3,) m/s^2, the scene file's."""
    @property
    def design(self) -> str: ...
    @property
    def rom(self) -> PathLike[str]:
        """The scene's "rom" (empty: none)."""
    def rest_positions(self) -> _F64:
        """(N, 3) m, base frame."""
    def solve(self, rest_lengths: Optional[_Vec] = None,
              body_acceleration: Optional[_Vec] = None,
              base_pose: Optional[_F64] = None,
              warm_start: Optional[_F64] = None,
              rom: Optional[Union[ReducedModel, _Path]] = None,
              full: bool = False) -> Equilibrium:
        """Equilibrium for rest_lengths (G,) m with the base accelerating at
        body_acceleration (3,) m/s^2, at base_pose (4, 4), from warm_start (N, 3) m; on the
        reduced model rom if given, or the scene's "rom" unless full (certified by the full
        model; RuntimeWarning when its loads leave the training box)."""


class ReducedModel:
    """A finger's reduced-order model: a ROM file of `softdrone rom train` (docs/rom.md)."""
    @staticmethod
    def load(path: _Path) -> ReducedModel: ...
    @property
    def path(self) -> PathLike[str]: ...
    @property
    def modes(self) -> int: ...
    @property
    def fingerprint(self) -> str:
        """Of the finger it was trained on (mesh, material, tendons, pins, contact)."""
    @property
    def basis(self) -> _F64:
        """(3N, r) POD modes, finger-frame displacements, rows node-major."""
    @property
    def summary(self) -> dict[str, Any]:
        """Sizes and errors against the full FEM, as `softdrone rom train --json`."""
    @property
    def training_box(self) -> dict[str, Any]:
        """rest_length_min_m, rest_length_max_m (per tendon), gravity_m_s2 (3,),
        max_acceleration_m_s2."""


def train_rom(scene: Scene, out: _Path, samples: int = 32, validation: int = 8,
              modes: int = 0, max_acceleration: float = 5.0, ecsw_tolerance: float = 1e-3,
              rest_length_range: Optional[tuple[float, float]] = None,
              progress: Optional[Callable[[str], None]] = None) -> ReducedModel:
    """Trains scene's finger (`softdrone rom train`) into OUT; rest_length_range (min, max) m
    defaults to the design's winch travel. Ctrl-C raises KeyboardInterrupt, writing nothing."""


class Reach:
    """A FEM reach sweep of finger 0; per-step arrays have S rows (rest state first)."""
    @property
    def status(self) -> str: ...
    @property
    def stop_reason(self) -> str: ...
    @property
    def nodes(self) -> int: ...
    @property
    def tets(self) -> int: ...
    @property
    def seconds(self) -> float: ...
    @property
    def workspace_m2(self) -> float: ...
    @property
    def fingertip_stiffness_n_per_m(self) -> float:
        """N/m of the straight finger; NaN unless asked for."""
    @property
    def max_path_distance_m(self) -> float: ...
    @property
    def rms_path_distance_m(self) -> float: ...
    @property
    def max_reach_difference_m(self) -> float: ...
    @property
    def max_tip_offplane_m(self) -> float: ...
    @property
    def final_joint1_rad(self) -> float: ...
    @property
    def base_m(self) -> _F64: ...
    @property
    def flexor_rest_length_m(self) -> _F64:
        """(S,) m."""
    @property
    def reach_m(self) -> _F64:
        """(S,) m."""
    @property
    def flexor_tension_n(self) -> _F64:
        """(S,) N."""
    @property
    def tips_m(self) -> _F64:
        """(S, 3) m, gripper frame."""
    @property
    def joint_angles_rad(self) -> _F64:
        """(S, 3) rad, closing positive."""
    def to_json(self) -> dict[str, Any]:
        """The `fem` object of `softdrone reach --model fem --json`."""


def reach(design: Design, steps: int = 30, edge_length_m: float = 0.008,
          element_order: int = 2, gravity: bool = False, fingertip_stiffness: bool = False,
          flexor_rest_length_end_m: float = 0.0, tendon_stiffness_n_per_m: float = 1.0e4,
          self_contact: bool = True, tolerance: Optional[float] = None) -> Reach:
    """The FEM reach sweep of DESIGN's finger 0."""


class IkResult:
    @property
    def status(self) -> str: ...
    @property
    def converged(self) -> bool: ...
    @property
    def rest_lengths_m(self) -> _F64:
        """(4,) m."""
    @property
    def initial_rest_lengths_m(self) -> _F64:
        """(4,) m."""
    @property
    def fingertips(self) -> _F64:
        """(F, 3) m, world frame."""
    @property
    def objective(self) -> float: ...
    @property
    def initial_objective(self) -> float: ...
    @property
    def kkt_error(self) -> float: ...
    @property
    def iterations(self) -> int: ...
    @property
    def solves(self) -> int: ...
    @property
    def failed_trials(self) -> int: ...
    @property
    def newton_iterations(self) -> int: ...
    @property
    def time_s(self) -> float: ...
    @property
    def report(self) -> str: ...
    @property
    def model(self) -> str:
        """fem, or rom (ik(..., rom=...))."""
    @property
    def rom(self) -> Optional[dict[str, Any]]:
        """On the reduced model, the full model's certificate of the answer; else None."""
    @property
    def polish(self) -> Optional[dict[str, Any]]:
        """With polish=True: the full FEM at the answer (fingertip_shift_m, objective, ...)."""


def ik(scene: Scene, target: _Vec, objective: str = "grasp",
       drone_position: Optional[_Vec] = None, base_pose: Optional[_F64] = None,
       body_acceleration: Optional[_Vec] = None, method: str = "ipopt",
       strategy: str = "trust-region", initial: Optional[_Vec] = None,
       max_iterations: int = 200,
       rom: Optional[Union[ReducedModel, _Path]] = None, polish: bool = False,
       full: bool = False) -> IkResult:
    """Rest lengths optimising the objective (grasp | approach-c1 | approach-c2) for the
    target centroid (3,) m inside the scene design's winch travel; the equilibria on the
    reduced model rom if given."""


class GraspPlan:
    """An open-loop grasp plan (docs/ik.md)."""
    @property
    def status(self) -> str:
        """converged, solvable_edge or ik_failed."""
    @property
    def model(self) -> str:
        """fem, rom (the plan's "rom") or kinematic."""
    @property
    def rom(self) -> Optional[dict[str, Any]]:
        """On a reduced model, the certificate of the grasp IK's answer; else None."""
    @property
    def t_a_s(self) -> float: ...
    @property
    def t_g_s(self) -> float: ...
    @property
    def t_f_s(self) -> float: ...
    @property
    def leading_fingers(self) -> list[int]: ...
    @property
    def initial_rest_lengths_m(self) -> _F64:
        """(4,) m."""
    @property
    def approach(self) -> IkResult:
        """The IK at t_a."""
    @property
    def grasp(self) -> IkResult:
        """The IK at t_g."""
    @property
    def j_tendon_m_s(self) -> float: ...
    @property
    def time_s(self) -> float: ...
    def rest_lengths(self, t: npt.ArrayLike) -> _F64:
        """The schedule l(t) (m) at times T (any shape): shape T.shape + (4,)."""
    def setpoints(self) -> bytes:
        """The microcontroller byte stream (setpoints.bin)."""


def plan_grasp(plan: _Path, full: bool = False) -> GraspPlan:
    """Plans the grasp of a plan file (its FEM scene, or the kinematic stand-in); writes nothing."""


class PiecewisePolynomial:
    """Outputs x, y, z (m) and yaw (rad) over time (s)."""
    @property
    def start_time(self) -> float: ...
    @property
    def end_time(self) -> float: ...
    @property
    def segments(self) -> int: ...
    @property
    def degree(self) -> int: ...
    @property
    def times(self) -> list[float]:
        """Waypoint times (s)."""
    @property
    def coefficients(self) -> list[_F64]:
        """Per segment (degree + 1, 4) coefficients of tau^k, tau in [0, 1]."""
    def __call__(self, t: npt.ArrayLike, order: int = 0) -> _F64:
        """The ORDER-th time derivative at times T (any shape): shape T.shape + (4,)."""
    def snap_cost_per_output(self) -> _F64:
        """(4,)."""


class MinSnapResult:
    @property
    def trajectory(self) -> PiecewisePolynomial: ...
    @property
    def snap_cost(self) -> float: ...
    @property
    def constraint_residual(self) -> float: ...
    @property
    def free_derivative_jump(self) -> float:
        """NaN unless degree 7."""


def min_snap(spec: _Path) -> MinSnapResult:
    """The minimum-snap trajectory of a trajectory file."""


class SimulationResult:
    """One closed-loop flight; histories have one row per control step (N)."""
    @property
    def status(self) -> str:
        """ok or diverged."""
    @property
    def final_position_error_m(self) -> float: ...
    @property
    def decay_95_s(self) -> float:
        """NaN if the error never stays below 5 % of its start."""
    @property
    def max_position_error_m(self) -> float: ...
    @property
    def saturated_steps(self) -> int: ...
    @property
    def load_solves(self) -> int: ...
    @property
    def load_failed_solves(self) -> int: ...
    @property
    def load_worst_residual(self) -> float: ...
    @property
    def time(self) -> _F64:
        """(N,) s."""
    @property
    def position(self) -> _F64:
        """(N, 3) m."""
    @property
    def velocity(self) -> _F64:
        """(N, 3) m/s."""
    @property
    def rotation(self) -> _F64:
        """(N, 9) body to world, row-major per step."""
    @property
    def angular_velocity(self) -> _F64:
        """(N, 3) rad/s, body frame."""
    @property
    def desired_position(self) -> _F64:
        """(N, 3) m."""
    @property
    def desired_velocity(self) -> _F64:
        """(N, 3) m/s."""
    @property
    def rotor_forces(self) -> _F64:
        """(N, 4) N."""
    @property
    def error_position(self) -> _F64:
        """(N,) m."""
    @property
    def error_velocity(self) -> _F64:
        """(N,) m/s."""
    @property
    def error_rotation(self) -> _F64:
        """(N,)."""
    @property
    def thrust(self) -> _F64:
        """(N,) N."""


def simulate(spec: _Path) -> list[SimulationResult]:
    """Every run of a simulation file (one per target, or the reference); writes nothing."""


class StabilityResult:
    """The answer of stability()."""
    @property
    def ok(self) -> bool:
        """Both simulations ended ok (the CLI's exit code 0)."""
    @property
    def status(self) -> str: ...
    @property
    def report(self) -> dict[str, Any]:
        """The object of `softdrone stability --json`."""
    @property
    def attitude(self) -> Optional[dict[str, Any]]:
        """The attitude loop: (S,) arrays t (s), theta, omega (rad/s), evx, evz (m/s),
        theta_d, e_r, e_omega, load_torque (N m), v_theta, v_v, theta_eq, ev_stable; status."""
    @property
    def coupled(self) -> Optional[dict[str, Any]]:
        """The coupled attitude + velocity loop, the same columns."""


def stability(config: Optional[_Path] = None, *, k_v: Optional[float] = None,
              k_r: Optional[float] = None, k_omega: Optional[float] = None,
              mass: Optional[float] = None, inertia: Optional[float] = None,
              m_L: Optional[float] = None, theta_d: Optional[float] = None,
              theta0: Optional[float] = None, duration: Optional[float] = None,
              load: Optional[str] = None) -> StabilityResult:
    """Theorem 2 numerics (`softdrone stability`); keywords replace the config file's keys.
    load: rigid | soft:S | table:FILE | fem:SCENE.json."""


def stability_study(study: _Path, out: _Path) -> dict[str, Any]:
    """The Theorem 2 sweep of a study file into OUT (`softdrone stability --study`)."""


def export_mold(design: Design, out: Optional[_Path] = None, wall_m: float = 0.008,
                clearance_m: float = 0.0002) -> dict[str, Any]:
    """The mold report of `softdrone export-mold --json`; with OUT, its files too."""


def _timed_cpp_solves(scene: Scene, repetitions: int) -> list[float]:
    """Wall seconds of EquilibriumSolver::solve calls timed in C++ (the overhead benchmark)."""


class _StudyModule:
    """softdrone.study: design studies (docs/study.md)."""
    @staticmethod
    def run(study: _Path, out: _Path, shard: str = "0/1", threads: int = 0,
            progress: Optional[Callable[[int, int], Optional[bool]]] = None) -> dict[str, Any]:
        """Evaluates the study's samples into the HDF5 table OUT (resumed if it exists);
        PROGRESS(done, pending) after each row, False stops. The summary of
        `softdrone study run --json`."""
    @staticmethod
    def read_table(path: _Path) -> dict[str, Any]:
        """columns, index (R,) int64, status, reason, time_s (R,), values (R, C) float64."""


study: _StudyModule
