"""
windres C++ core: buffers, reservation grid, pairwise delays, schedule search, simulator
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__ = ['BottleneckMatching', 'BufferKind', 'BufferShape', 'Compatibility', 'DelayMatrix', 'DownwashModel', 'DownwashParams', 'DroneProfile', 'Footprint', 'Formation', 'Frustum', 'GoalSwapOptions', 'GoalSwapResult', 'GridSpec', 'GrowingCylinder', 'Leg', 'MotionLimits', 'NeighborMode', 'OctreeReservationGrid', 'PairModes', 'PolynomialTrajectory', 'PoseBoundPairs', 'ReservationGrid', 'ReservationKind', 'ReservationResult', 'ReservationStatus', 'RotorGeometry', 'RunResult', 'Schedule', 'ScheduleOptions', 'SequentialLegs', 'SimConfig', 'SimDrone', 'SmoothPairs', 'StaticClearance', 'StoppingDistanceTable', 'StraightLineMotion', 'TrackingGains', 'ValidationReport', 'VerticalSolid', 'Violation', 'WaypointPath', 'WindReadings', 'bottleneck_matching', 'compute_footprint', 'exchange_goals', 'find_path', 'fit_wind_shape', 'maximum_matching', 'optimize_by_goal_swapping', 'schedule_from_order', 'sequential_legs', 'sim_drone_from_profile', 'sim_run_plan', 'sim_run_reactive', 'sim_run_references', 'sim_threads_for', 'standard_detours', 'straight_line_durations', 'swept_cylinder_overlaps_box', 'validate_continuous']
class BottleneckMatching:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @property
    def col_of_row(self) -> list[int]:
        ...
    @property
    def perfect(self) -> bool:
        ...
    @property
    def reached(self) -> list[int]:
        ...
    @property
    def threshold(self) -> float:
        ...
    @property
    def witness(self) -> list[int]:
        ...
    @property
    def witness_is_columns(self) -> bool:
        ...
class BufferKind:
    """
    Members:
    
      SAFETY
    
      WIND
    """
    SAFETY: typing.ClassVar[BufferKind]  # value = <BufferKind.SAFETY: 0>
    WIND: typing.ClassVar[BufferKind]  # value = <BufferKind.WIND: 1>
    __members__: typing.ClassVar[dict[str, BufferKind]]  # value = {'SAFETY': <BufferKind.SAFETY: 0>, 'WIND': <BufferKind.WIND: 1>}
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @typing.overload
    def __eq__(self, other: BufferKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: BufferKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class BufferShape:
    """
    A buffer at one instant (exact geometry; FCL for wind shapes)
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @staticmethod
    def safety(profile: DroneProfile, position: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], sides: typing.SupportsInt | typing.SupportsIndex = 32) -> BufferShape:
        ...
    @staticmethod
    def wind(profile: DroneProfile, position: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], sides: typing.SupportsInt | typing.SupportsIndex = 32) -> BufferShape:
        ...
    def overlaps(self, other: BufferShape) -> bool:
        ...
class Compatibility:
    """
    Members:
    
      PARTIAL
    
      FULL
    """
    FULL: typing.ClassVar[Compatibility]  # value = <Compatibility.FULL: 1>
    PARTIAL: typing.ClassVar[Compatibility]  # value = <Compatibility.PARTIAL: 0>
    __members__: typing.ClassVar[dict[str, Compatibility]]  # value = {'PARTIAL': <Compatibility.PARTIAL: 0>, 'FULL': <Compatibility.FULL: 1>}
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @typing.overload
    def __eq__(self, other: Compatibility) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: Compatibility) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class DelayMatrix:
    """
    delta_ij in grid steps; -1 where it does not exist
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def must_precede_pairs(self) -> numpy.typing.NDArray[numpy.int32]:
        """
        (i, j) rows: drone i must fly before drone j (delta_ji does not exist), over constrained pairs only
        """
    def to_numpy(self) -> numpy.typing.NDArray[numpy.int64]:
        ...
    @property
    def constrained_pairs(self) -> int:
        ...
    @property
    def size(self) -> int:
        ...
class DownwashModel:
    """
    Momentum-theory round jet below a drone
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, drone: SimDrone, params: DownwashParams) -> None:
        ...
    def air_velocity(self, source: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], source_velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def centreline_speed(self, depth: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def half_width(self, depth: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def hover_speed(self, height: typing.SupportsFloat | typing.SupportsIndex, radius: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def hover_speeds(self, heights: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], radii: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    def travel_time(self, depth: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    @property
    def core_radius(self) -> float:
        ...
    @property
    def exit_velocity(self) -> float:
        ...
    @property
    def hover_induced_velocity(self) -> float:
        ...
    @property
    def push_gain(self) -> float:
        ...
    @property
    def reach_above(self) -> float:
        ...
    @property
    def reach_below(self) -> float:
        ...
    @property
    def reach_radius_hover(self) -> float:
        ...
class DownwashParams:
    """
    Jet model parameters (docs/simulator.md)
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self) -> None:
        ...
    @property
    def air_density(self) -> float:
        ...
    @air_density.setter
    def air_density(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cutoff_speed(self) -> float:
        ...
    @cutoff_speed.setter
    def cutoff_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gravity(self) -> float:
        ...
    @gravity.setter
    def gravity(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def push_coefficient(self) -> float:
        ...
    @push_coefficient.setter
    def push_coefficient(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def push_exponent(self) -> float:
        ...
    @push_exponent.setter
    def push_exponent(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def spreading_rate(self) -> float:
        ...
    @spreading_rate.setter
    def spreading_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DroneProfile:
    """
    A drone type: size, limits, stopping distances, wind field and buffers (paper Sec. IV)
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, name: str, body_radius: typing.SupportsFloat | typing.SupportsIndex, body_height: typing.SupportsFloat | typing.SupportsIndex, safety_radius: typing.SupportsFloat | typing.SupportsIndex, safety_height: typing.SupportsFloat | typing.SupportsIndex, limits: MotionLimits, rotor: RotorGeometry, stopping: StoppingDistanceTable, wind_readings: WindReadings, wind_threshold: typing.SupportsFloat | typing.SupportsIndex, wind_growth_per_speed: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def stopping_distance(self, velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> float:
        ...
    def stopping_distances(self, velocities: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        stopping_distance of each row of an (N, 3) array of velocities
        """
    def wind_scale(self, speed: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def wind_shape(self, speed: typing.SupportsFloat | typing.SupportsIndex) -> VerticalSolid:
        ...
    @property
    def body_height(self) -> float:
        ...
    @property
    def body_radius(self) -> float:
        ...
    @property
    def hover_wind_shape(self) -> VerticalSolid:
        ...
    @property
    def limits(self) -> MotionLimits:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def rotor(self) -> RotorGeometry:
        ...
    @property
    def safety_height(self) -> float:
        ...
    @property
    def safety_radius(self) -> float:
        ...
    @property
    def safety_shape(self) -> VerticalSolid:
        ...
    @property
    def stopping(self) -> StoppingDistanceTable:
        ...
    @property
    def wind_growth_per_speed(self) -> float:
        ...
    @property
    def wind_readings(self) -> WindReadings:
        ...
    @property
    def wind_threshold(self) -> float:
        ...
class Footprint:
    """
    Safety and wind footprints of one flight (runs of steps per cell)
    """
    AFTER_ARRIVAL: typing.ClassVar[int] = 2147483647
    BEFORE_START: typing.ClassVar[int] = -2147483648
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def runs(self, grid: GridSpec, kind: BufferKind) -> dict:
        """
        dict of numpy arrays: centres (k,3), first (k,), last (k,)
        """
    @property
    def flight_steps(self) -> int:
        ...
    @property
    def safety_run_count(self) -> int:
        ...
    @property
    def wind_run_count(self) -> int:
        ...
class Formation:
    """
    The flights (straight lines or detours) and footprints of a formation plan
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, profile: DroneProfile, starts: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], goals: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], grid: GridSpec, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def brute_force_delay(self, i: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex, mode: Compatibility) -> int | None:
        ...
    def chain(self, first: typing.SupportsInt | typing.SupportsIndex, next: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def check_interval(self, exact_interval: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def delays(self, modes: PairModes, exact_interval: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> DelayMatrix:
        ...
    def footprint(self, i: typing.SupportsInt | typing.SupportsIndex) -> Footprint:
        ...
    def footprint_runs(self) -> tuple[int, int]:
        ...
    def motion(self, i: typing.SupportsInt | typing.SupportsIndex) -> StraightLineMotion:
        ...
    def sampled(self, i: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def schedule(self, modes: PairModes, options: ScheduleOptions) -> Schedule:
        ...
    def set_goal(self, i: typing.SupportsInt | typing.SupportsIndex, goal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    def set_path(self, i: typing.SupportsInt | typing.SupportsIndex, path: WaypointPath, sample_dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def set_sampled_trajectory(self, i: typing.SupportsInt | typing.SupportsIndex, positions: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], sample_dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        Reserve drone i along sampled positions (K, 3) every sample_dt s from its start time
        """
    def validate(self, start_times: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], mode: Compatibility, exact_interval: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> ValidationReport:
        ...
    @property
    def durations(self) -> list[float]:
        ...
    @property
    def grid(self) -> GridSpec:
        ...
    @property
    def size(self) -> int:
        ...
class Frustum:
    """
    Vertical frustum relative to the drone centre (z up); a cylinder when r_top == r_bottom
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, z_bottom: typing.SupportsFloat | typing.SupportsIndex, z_top: typing.SupportsFloat | typing.SupportsIndex, r_bottom: typing.SupportsFloat | typing.SupportsIndex, r_top: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def r_bottom(self) -> float:
        ...
    @property
    def r_top(self) -> float:
        ...
    @property
    def z_bottom(self) -> float:
        ...
    @property
    def z_top(self) -> float:
        ...
class GoalSwapOptions:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, k_max: typing.SupportsInt | typing.SupportsIndex = 40, candidates: typing.SupportsInt | typing.SupportsIndex = 40, seed: typing.SupportsInt | typing.SupportsIndex = 0, schedule: ScheduleOptions = ...) -> None:
        ...
class GoalSwapResult:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @property
    def assignment(self) -> list[int]:
        ...
    @property
    def initial_makespan(self) -> float:
        ...
    @property
    def schedule(self) -> Schedule:
        ...
    @property
    def swaps_kept(self) -> int:
        ...
    @property
    def swaps_tried(self) -> int:
        ...
class GridSpec:
    """
    Reservation grid resolution: cell size (m) and time step (s)
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, cell: typing.SupportsFloat | typing.SupportsIndex, dt: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def cell_center(self, point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def key(self, point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> typing.Annotated[list[int], "FixedSize(3)"]:
        """
        OctoMap key (OcTreeKey) of the cell containing point
        """
    @property
    def cell(self) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
class GrowingCylinder:
    """
    A vertical cylinder (radius, half height) growing with speed
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, radius: typing.SupportsFloat | typing.SupportsIndex, half_height: typing.SupportsFloat | typing.SupportsIndex, radius_per_speed: typing.SupportsFloat | typing.SupportsIndex = 0.0, half_height_per_speed: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
class Leg:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @property
    def drone(self) -> int:
        ...
    @property
    def waypoints(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
class MotionLimits:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, v_horizontal: typing.SupportsFloat | typing.SupportsIndex, v_vertical: typing.SupportsFloat | typing.SupportsIndex, a_horizontal: typing.SupportsFloat | typing.SupportsIndex, a_vertical: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def a_horizontal(self) -> float:
        ...
    @property
    def a_vertical(self) -> float:
        ...
    @property
    def v_horizontal(self) -> float:
        ...
    @property
    def v_vertical(self) -> float:
        ...
class NeighborMode:
    """
    Members:
    
      auto
    
      grid
    
      all_pairs
    """
    __members__: typing.ClassVar[dict[str, NeighborMode]]  # value = {'auto': <NeighborMode.auto: 0>, 'grid': <NeighborMode.grid: 1>, 'all_pairs': <NeighborMode.all_pairs: 2>}
    all_pairs: typing.ClassVar[NeighborMode]  # value = <NeighborMode.all_pairs: 2>
    auto: typing.ClassVar[NeighborMode]  # value = <NeighborMode.auto: 0>
    grid: typing.ClassVar[NeighborMode]  # value = <NeighborMode.grid: 1>
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @typing.overload
    def __eq__(self, other: NeighborMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: NeighborMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class OctreeReservationGrid:
    """
    Space-time reservation grid (paper Sec. V); tiles are (OctoMap cell, step)
    """
    backend: typing.ClassVar[str] = 'octree(OcTreeDataNode)'
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, grid: GridSpec) -> None:
        ...
    def reserve(self, point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], first: typing.SupportsInt | typing.SupportsIndex, last: typing.SupportsInt | typing.SupportsIndex, drone: typing.SupportsInt | typing.SupportsIndex, kind: ReservationKind) -> ReservationResult:
        """
        Reserve the tiles (cell containing point, step) for step in [first, last]
        """
    @property
    def cell_count(self) -> int:
        ...
class PairModes:
    """
    Compatibility per pair: a base mode and the pairs held to partial
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, base: Compatibility, relaxed: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]] = []) -> None:
        ...
    def of(self, i: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex) -> Compatibility:
        ...
    @property
    def base(self) -> Compatibility:
        ...
    @property
    def relaxed(self) -> list[tuple[int, int]]:
        ...
class PolynomialTrajectory:
    """
    Piecewise polynomial (degree <= 7, ascending powers)
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, pieces: collections.abc.Sequence[tuple[typing.SupportsFloat | typing.SupportsIndex, typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 8]"]]], hold: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    def acceleration(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def position(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def velocity(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def duration(self) -> float:
        ...
    @property
    def pieces(self) -> list[tuple[float, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 8]"]]]:
        ...
class PoseBoundPairs:
    """
    Pairs wind-bound at their starts (drones) and goals (goal rows)
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, base: Compatibility, start_drones: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]], goal_rows: collections.abc.Sequence[tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]]) -> None:
        ...
    def modes_for(self, assignment: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> PairModes:
        ...
class ReservationGrid:
    """
    Space-time reservation grid (paper Sec. V); tiles are (OctoMap cell, step)
    """
    backend: typing.ClassVar[str] = 'hash(OcTreeKey)'
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, grid: GridSpec) -> None:
        ...
    def reserve(self, point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], first: typing.SupportsInt | typing.SupportsIndex, last: typing.SupportsInt | typing.SupportsIndex, drone: typing.SupportsInt | typing.SupportsIndex, kind: ReservationKind) -> ReservationResult:
        """
        Reserve the tiles (cell containing point, step) for step in [first, last]
        """
    @property
    def cell_count(self) -> int:
        ...
class ReservationKind:
    """
    Members:
    
      EXCLUSIVE
    
      NON_EXCLUSIVE
    
      WIND_RECORD
    """
    EXCLUSIVE: typing.ClassVar[ReservationKind]  # value = <ReservationKind.EXCLUSIVE: 0>
    NON_EXCLUSIVE: typing.ClassVar[ReservationKind]  # value = <ReservationKind.NON_EXCLUSIVE: 1>
    WIND_RECORD: typing.ClassVar[ReservationKind]  # value = <ReservationKind.WIND_RECORD: 2>
    __members__: typing.ClassVar[dict[str, ReservationKind]]  # value = {'EXCLUSIVE': <ReservationKind.EXCLUSIVE: 0>, 'NON_EXCLUSIVE': <ReservationKind.NON_EXCLUSIVE: 1>, 'WIND_RECORD': <ReservationKind.WIND_RECORD: 2>}
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @typing.overload
    def __eq__(self, other: ReservationKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ReservationKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ReservationResult:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __repr__(self) -> str:
        ...
    @property
    def entering(self) -> int:
        ...
    @property
    def other(self) -> int:
        ...
    @property
    def other_kind(self) -> ReservationKind:
        ...
    @property
    def status(self) -> ReservationStatus:
        ...
    @property
    def step(self) -> int:
        ...
class ReservationStatus:
    """
    Members:
    
      OK
    
      CONFLICT
    
      WIND_ENTRY
    """
    CONFLICT: typing.ClassVar[ReservationStatus]  # value = <ReservationStatus.CONFLICT: 1>
    OK: typing.ClassVar[ReservationStatus]  # value = <ReservationStatus.OK: 0>
    WIND_ENTRY: typing.ClassVar[ReservationStatus]  # value = <ReservationStatus.WIND_ENTRY: 2>
    __members__: typing.ClassVar[dict[str, ReservationStatus]]  # value = {'OK': <ReservationStatus.OK: 0>, 'CONFLICT': <ReservationStatus.CONFLICT: 1>, 'WIND_ENTRY': <ReservationStatus.WIND_ENTRY: 2>}
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @typing.overload
    def __eq__(self, other: ReservationStatus) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ReservationStatus) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class RotorGeometry:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, mass: typing.SupportsFloat | typing.SupportsIndex, rotor_count: typing.SupportsInt | typing.SupportsIndex, rotor_radius: typing.SupportsFloat | typing.SupportsIndex, arm_length: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def arm_length(self) -> float:
        ...
    @property
    def mass(self) -> float:
        ...
    @property
    def rotor_count(self) -> int:
        ...
    @property
    def rotor_radius(self) -> float:
        ...
class RunResult:
    """
    Raw outcome of one simulation run
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @property
    def collisions(self) -> list:
        ...
    @property
    def controller(self) -> str:
        ...
    @property
    def deadlock(self) -> bool:
        ...
    @property
    def deadlock_time(self) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def end_time(self) -> float:
        ...
    @property
    def makespan(self) -> float:
        ...
    @property
    def min_separation(self) -> float:
        ...
    @property
    def min_separation_i(self) -> int:
        ...
    @property
    def min_separation_j(self) -> int:
        ...
    @property
    def min_separation_time(self) -> float:
        ...
    @property
    def n(self) -> int:
        ...
    @property
    def neighbor_builds(self) -> int:
        """
        steps that rebuilt the neighbour grid and candidate lists (grid mode; the lists are reused while the skin lasts)
        """
    @property
    def positions(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def reached(self) -> bool:
        ...
    @property
    def steps(self) -> int:
        ...
    @property
    def timed_out(self) -> bool:
        ...
    @property
    def times(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def velocities(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def wall_seconds(self) -> float:
        ...
    @property
    def wind_time(self) -> list[float]:
        ...
class Schedule:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @property
    def evaluations(self) -> int:
        ...
    @property
    def improvements(self) -> int:
        ...
    @property
    def lower_bound(self) -> float:
        ...
    @property
    def makespan(self) -> float:
        ...
    @property
    def order(self) -> list[int]:
        ...
    @property
    def start_steps(self) -> list[int]:
        ...
class ScheduleOptions:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, k_max: typing.SupportsInt | typing.SupportsIndex = 200, restarts: typing.SupportsInt | typing.SupportsIndex = 8, seed: typing.SupportsInt | typing.SupportsIndex = 0, independent_pairs: bool = True, exact_interval: typing.SupportsFloat | typing.SupportsIndex = 0.02) -> None:
        ...
    @property
    def exact_interval(self) -> float:
        ...
    @property
    def independent_pairs(self) -> bool:
        ...
    @property
    def k_max(self) -> int:
        ...
    @property
    def restarts(self) -> int:
        ...
    @property
    def seed(self) -> int:
        ...
class SequentialLegs:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @property
    def detoured_drones(self) -> int:
        ...
    @property
    def legs(self) -> list[Leg]:
        ...
    @property
    def parked_drones(self) -> int:
        ...
class SimConfig:
    """
    Simulation settings
    """
    downwash: DownwashParams
    gains: TrackingGains
    neighbors: NeighborMode
    record: bool
    stop_when_done: bool
    wind: bool
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self) -> None:
        ...
    @property
    def deadlock_distance(self) -> float:
        ...
    @deadlock_distance.setter
    def deadlock_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def deadlock_window(self) -> float:
        ...
    @deadlock_window.setter
    def deadlock_window(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dt(self) -> float:
        ...
    @dt.setter
    def dt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def goal_tolerance(self) -> float:
        ...
    @goal_tolerance.setter
    def goal_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_time(self) -> float:
        ...
    @max_time.setter
    def max_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def neighbor_skin(self) -> float:
        ...
    @neighbor_skin.setter
    def neighbor_skin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def noise_std(self) -> float:
        ...
    @noise_std.setter
    def noise_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def record_interval(self) -> float:
        ...
    @record_interval.setter
    def record_interval(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rejection_reserve_horizontal(self) -> float:
        ...
    @rejection_reserve_horizontal.setter
    def rejection_reserve_horizontal(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rejection_reserve_vertical(self) -> float:
        ...
    @rejection_reserve_vertical.setter
    def rejection_reserve_vertical(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rejection_time_constant(self) -> float:
        ...
    @rejection_time_constant.setter
    def rejection_time_constant(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def separation_radius(self) -> float:
        ...
    @separation_radius.setter
    def separation_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def settle_time(self) -> float:
        ...
    @settle_time.setter
    def settle_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def threads(self) -> int:
        """
        threads that share each step (0: automatic)
        """
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class SimDrone:
    """
    Physical data of a simulated drone (from a DroneProfile)
    """
    limits: MotionLimits
    wind_shape: VerticalSolid
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self) -> None:
        ...
    def check(self) -> None:
        ...
    def copy(self) -> SimDrone:
        """
        An independent copy
        """
    def in_wind_buffer(self, local_point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], speed: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        ...
    def stopping_distance(self, velocity: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> float:
        ...
    @property
    def arm_length(self) -> float:
        ...
    @arm_length.setter
    def arm_length(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def body_height(self) -> float:
        ...
    @body_height.setter
    def body_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def body_radius(self) -> float:
        ...
    @body_radius.setter
    def body_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass(self) -> float:
        ...
    @mass.setter
    def mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_count(self) -> int:
        ...
    @rotor_count.setter
    def rotor_count(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def rotor_radius(self) -> float:
        ...
    @rotor_radius.setter
    def rotor_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def safety_height(self) -> float:
        ...
    @safety_height.setter
    def safety_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def safety_radius(self) -> float:
        ...
    @safety_radius.setter
    def safety_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wind_growth_per_speed(self) -> float:
        ...
    @wind_growth_per_speed.setter
    def wind_growth_per_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SmoothPairs:
    """
    The smooth programme's pair gaps and rows for one horizon
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, partial: GrowingCylinder, full: GrowingCylinder, level_band: typing.SupportsFloat | typing.SupportsIndex, margin: typing.SupportsFloat | typing.SupportsIndex, near: typing.SupportsFloat | typing.SupportsIndex, prune_slack: typing.SupportsFloat | typing.SupportsIndex, accept: typing.SupportsFloat | typing.SupportsIndex, cap_radius: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], cap_half: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], margin_radius: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], margin_half: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], both: typing.Annotated[numpy.typing.ArrayLike, numpy.bool], relaxed: typing.Annotated[numpy.typing.ArrayLike, numpy.bool]) -> None:
        ...
    def gaps(self, i: typing.SupportsInt | typing.SupportsIndex, positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], velocities: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], kappas: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], others: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> numpy.typing.NDArray[numpy.float64]:
        """
        Drone i's gap to each of others at every sample, (samples, len(others))
        """
    def near_drones(self, i: typing.SupportsInt | typing.SupportsIndex, positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], velocities: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], kappas: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list[int]:
        ...
    def rows(self, i: typing.SupportsInt | typing.SupportsIndex, positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], velocities: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], kappas: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.int64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        Drone i's rows (samples, weights (m, 3), kappas, lows): weights . (p + kappa v) >= low
        """
    def shortfalls(self, positions: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], velocities: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], kappas: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], threads: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.typing.NDArray[numpy.float64]:
        """
        (drones, 2): each drone's largest shortfall beyond clear and beyond accept of the margin
        """
class StaticClearance:
    """
    Clearance checks against drones hovering where they are
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, profile: DroneProfile, interval: typing.SupportsFloat | typing.SupportsIndex, step: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def arrival_clear(self, p: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], mode: Compatibility) -> bool:
        ...
    def departure_clear(self, p: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], mode: Compatibility) -> bool:
        ...
    def flight_clash(self, a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], mode: Compatibility) -> bool:
        ...
    def hover_clash(self, p: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], mode: Compatibility) -> bool:
        ...
    def stranded_pairs(self, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], pairs: typing.Annotated[numpy.typing.ArrayLike, numpy.int32, "[m, 2]"], arriving: bool) -> list[bool]:
        """
        For each pair (i, j): under full compatibility, can neither drone arrive (leave) while the other hovers at its point?
        """
    @property
    def approach_reach_xy(self) -> float:
        ...
    @property
    def approach_reach_z(self) -> float:
        ...
    @property
    def hover_reach_xy(self) -> float:
        ...
    @property
    def hover_reach_z(self) -> float:
        ...
    @property
    def reach_xy(self) -> float:
        ...
    @property
    def reach_z(self) -> float:
        ...
class StoppingDistanceTable:
    """
    Measured stopping distance s(speed, elevation), paper Fig. 3
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __call__(self, speed: typing.SupportsFloat | typing.SupportsIndex, elevation: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def __init__(self, speeds: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], elevations: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], distances: collections.abc.Sequence[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]]) -> None:
        ...
    @property
    def distances(self) -> list[list[float]]:
        ...
    @property
    def elevations(self) -> list[float]:
        ...
    @property
    def speeds(self) -> list[float]:
        ...
class StraightLineMotion:
    """
    Rest-to-rest straight-line flight within the limits (trapezoidal)
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, start: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], goal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], limits: MotionLimits) -> None:
        ...
    def position(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def to_polynomial(self) -> PolynomialTrajectory:
        ...
    def velocity(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def duration(self) -> float:
        ...
    @property
    def goal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def length(self) -> float:
        ...
    @property
    def peak_speed(self) -> float:
        ...
    @property
    def start(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class TrackingGains:
    """
    PD gains of the tracking controller (1/s^2, 1/s)
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @staticmethod
    def from_frequency(omega_h: typing.SupportsFloat | typing.SupportsIndex, zeta_h: typing.SupportsFloat | typing.SupportsIndex, omega_v: typing.SupportsFloat | typing.SupportsIndex, zeta_v: typing.SupportsFloat | typing.SupportsIndex) -> TrackingGains:
        ...
    def __init__(self) -> None:
        ...
    @property
    def kd_horizontal(self) -> float:
        ...
    @kd_horizontal.setter
    def kd_horizontal(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kd_vertical(self) -> float:
        ...
    @kd_vertical.setter
    def kd_vertical(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kp_horizontal(self) -> float:
        ...
    @kp_horizontal.setter
    def kp_horizontal(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kp_vertical(self) -> float:
        ...
    @kp_vertical.setter
    def kp_vertical(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ValidationReport:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @property
    def cells(self) -> int:
        ...
    @property
    def mode(self) -> Compatibility:
        ...
    @property
    def reservations(self) -> int:
        ...
    @property
    def unconfirmed(self) -> list[Violation]:
        ...
    @property
    def valid(self) -> bool:
        ...
    @property
    def violations(self) -> list[Violation]:
        ...
    @property
    def wind_entries(self) -> list[Violation]:
        ...
class VerticalSolid:
    """
    Union of vertical frusta on the drone's axis (safety or wind shape)
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, parts: collections.abc.Sequence[Frustum]) -> None:
        ...
    def contains(self, local_point: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> bool:
        ...
    def is_star_shaped_about_centre(self) -> bool:
        ...
    def radius_at(self, z: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def scaled(self, factor: typing.SupportsFloat | typing.SupportsIndex) -> VerticalSolid:
        ...
    @property
    def max_radius(self) -> float:
        ...
    @property
    def parts(self) -> list[Frustum]:
        ...
    @property
    def volume(self) -> float:
        ...
    @property
    def z_max(self) -> float:
        ...
    @property
    def z_min(self) -> float:
        ...
class Violation:
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __repr__(self) -> str:
        ...
    @property
    def drone_a(self) -> int:
        ...
    @property
    def drone_b(self) -> int:
        ...
    @property
    def place(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def time(self) -> float:
        ...
    @property
    def wind(self) -> bool:
        ...
class WaypointPath:
    """
    Rest-to-rest straight segments through waypoints, with holds
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    @staticmethod
    def step_aligned(waypoints: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]], limits: MotionLimits, step: typing.SupportsFloat | typing.SupportsIndex) -> WaypointPath:
        """
        The path holding at each inner waypoint until the next multiple of step
        """
    def __init__(self, waypoints: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]], limits: MotionLimits, holds: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex] = []) -> None:
        ...
    def aligned_to(self, step: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        ...
    def position(self, t: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def to_polynomial(self) -> PolynomialTrajectory:
        ...
    @property
    def duration(self) -> float:
        ...
    @property
    def holds(self) -> list[float]:
        ...
    @property
    def segments(self) -> list[StraightLineMotion]:
        ...
    @property
    def waypoints(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
class WindReadings:
    """
    Max wind speeds on an (height, radius) grid around a hovering drone, paper Fig. 4
    """
    @staticmethod
    def _pybind11_conduit_v1_(*args, **kwargs):
        ...
    def __init__(self, heights: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], radii: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], speeds: collections.abc.Sequence[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]]) -> None:
        ...
    @property
    def heights(self) -> list[float]:
        ...
    @property
    def radii(self) -> list[float]:
        ...
    @property
    def speeds(self) -> list[list[float]]:
        ...
def bottleneck_matching(n: typing.SupportsInt | typing.SupportsIndex, rows: typing.Annotated[numpy.typing.ArrayLike, numpy.int64], cols: typing.Annotated[numpy.typing.ArrayLike, numpy.int64], weights: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], initial: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = []) -> BottleneckMatching:
    """
    Least threshold whose edges hold a perfect matching, the matching, and a Hall witness
    """
def compute_footprint(profile: DroneProfile, motion: StraightLineMotion, grid: GridSpec, with_wind: bool = True) -> Footprint:
    ...
def exchange_goals(starts: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], goals: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], col_of_row: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], candidates: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], per_row: typing.SupportsInt | typing.SupportsIndex, limits: MotionLimits, time_bound: typing.SupportsFloat | typing.SupportsIndex) -> list[int]:
    """
    Pairwise goal trades lowering the squared distances, every flight within time_bound (s)
    """
def find_path(clearance: StaticClearance, a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], hovers: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], modes: collections.abc.Sequence[Compatibility], low: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], high: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], lattice: bool = True) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]] | None:
    """
    Waypoints from a to b clear of drones hovering at `hovers`, or None
    """
def fit_wind_shape(readings: WindReadings, threshold: typing.SupportsFloat | typing.SupportsIndex) -> VerticalSolid:
    """
    Smallest star-shaped cylinder + cone union containing every reading above the threshold
    """
def maximum_matching(n: typing.SupportsInt | typing.SupportsIndex, rows: typing.Annotated[numpy.typing.ArrayLike, numpy.int64], cols: typing.Annotated[numpy.typing.ArrayLike, numpy.int64], weights: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], limit: typing.SupportsFloat | typing.SupportsIndex = ..., initial: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = []) -> list[int]:
    """
    A maximum matching (column of each row, -1 = unmatched) of the edges with weight <= limit, grown from initial
    """
def optimize_by_goal_swapping(formation: ..., goals: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], assignment: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], bound: PoseBoundPairs, options: GoalSwapOptions) -> GoalSwapResult:
    """
    Algorithm 2: goal swapping with rescheduling; modifies the formation to the best assignment
    """
def schedule_from_order(delays: DelayMatrix, order: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], independent_pairs: bool = True) -> list[int]:
    ...
def sequential_legs(clearance: StaticClearance, starts: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], goals: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"], modes: PairModes, low: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], high: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], lattice: typing.SupportsFloat | typing.SupportsIndex = 0.1) -> SequentialLegs:
    """
    An order of flights, one drone at a time, each clear of the others where they hover (detours, parking)
    """
def sim_drone_from_profile(profile: DroneProfile) -> SimDrone:
    ...
def sim_run_plan(drone: SimDrone, starts: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], goals: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], start_times: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], trajectories: collections.abc.Sequence[PolynomialTrajectory], config: SimConfig = ..., scripted: collections.abc.Mapping[typing.SupportsInt | typing.SupportsIndex, typing.Annotated[numpy.typing.ArrayLike, numpy.float64]] = {}, scripted_dt: typing.SupportsFloat | typing.SupportsIndex = 0.01) -> RunResult:
    """
    Execute a timed plan (hover, track the polynomials, hold the goal); scripted drones replay positions
    """
def sim_run_reactive(drone: SimDrone, controller: str, starts: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], goals: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], config: SimConfig = ..., options: collections.abc.Mapping[str, typing.SupportsFloat | typing.SupportsIndex] = {}, scripted: collections.abc.Mapping[typing.SupportsInt | typing.SupportsIndex, typing.Annotated[numpy.typing.ArrayLike, numpy.float64]] = {}, scripted_dt: typing.SupportsFloat | typing.SupportsIndex = 0.01) -> RunResult:
    """
    Run a reactive baseline: 'im', 'bvc' or 'apf'; scripted drones replay positions
    """
def sim_run_references(drone: SimDrone, references: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], dt: typing.SupportsFloat | typing.SupportsIndex, scripted: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = [], config: SimConfig = ...) -> RunResult:
    """
    Every drone tracks its sampled reference (T, n, 3) (or replays it exactly where scripted[i])
    """
def sim_threads_for(threads: typing.SupportsInt | typing.SupportsIndex, drones: typing.SupportsInt | typing.SupportsIndex) -> int:
    """
    threads a simulation of `drones` drones uses when SimConfig.threads = `threads` (0: automatic)
    """
def standard_detours(a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], limits: MotionLimits) -> list[list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]]:
    """
    The standard detours from a to b (waypoint lists), quickest first
    """
def straight_line_durations(starts: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], goals: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], limits: MotionLimits) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    |Traj_i| for every start/goal row
    """
def swept_cylinder_overlaps_box(a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], radius: typing.SupportsFloat | typing.SupportsIndex, z_low: typing.SupportsFloat | typing.SupportsIndex, z_high: typing.SupportsFloat | typing.SupportsIndex, box_min: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], box_max: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> bool:
    ...
def validate_continuous(profile: DroneProfile, trajectories: collections.abc.Sequence[PolynomialTrajectory], start_times: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], sample_dt: typing.SupportsFloat | typing.SupportsIndex, mode: Compatibility, report_wind_entries: bool = True, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> ValidationReport:
    """
    Sample every trajectory every sample_dt seconds and test the buffers' exact geometry
    """
