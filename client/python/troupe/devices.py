"""One step's readings of a robot's five devices, and its command, with Player's field names.

The wire message (troupe_lcm.robot_data_t, docs/PROTOCOL.md) carries units in its
field names (px_m, ranges_m, ...); these views give the names Player's client
libraries use (position2d.px, laser.ranges, blobfinder.blobs, ...), in SI units:
metres, radians, seconds. GPS has no Player counterpart here: it is the robot's
global pose in the world frame (x, y, heading).

A model's listed devices (fiducial finders, ...) come as lists in its order,
with the field names and units of the C++ proxies (client/device_proxies.hpp).
"""
from dataclasses import dataclass, field
from enum import IntEnum
from typing import List

from troupe_lcm import fiducial_item_t, robot_data_t


class GripperAction(IntEnum):
    """gripper_cmd_t actions. An action is applied once, at the step it is sent; NONE lets a motion run."""
    NONE = 0
    OPEN = 1
    CLOSE = 2
    LIFT = 3
    LOWER = 4
    STOP = 5


class PaddleState(IntEnum):
    """Player's gripper states (PLAYER_GRIPPER_STATE_OPEN, _CLOSED, _MOVING); NONE: the robot's model has no gripper."""
    NONE = 0
    OPEN = 1
    CLOSED = 2
    MOVING = 3


class LiftState(IntEnum):
    NONE = 0
    DOWN = 1
    UP = 2
    MOVING = 3


@dataclass
class Position2d:
    px: float      # odometry, metres, in the robot's start frame
    py: float
    pa: float      # odometry heading, radians
    vx: float      # measured forward speed, m/s
    vy: float
    va: float      # measured turn rate, rad/s
    stall: bool


@dataclass
class Laser:
    ranges: List[float]   # metres, from min_angle to max_angle
    min_angle: float      # radians, robot frame, CCW positive
    max_angle: float
    resolution: float     # radians between samples
    max_range: float      # metres; nothing seen reads exactly this

    @property
    def scan_count(self) -> int:
        return len(self.ranges)

    def bearing(self, i: int) -> float:
        return self.min_angle + i * self.resolution


@dataclass
class Blob:
    id: int
    color: int     # 0xRRGGBB: red 0xFF0000, green 0x00FF00, blue 0x0000FF
    area: int      # pixels
    x: int         # centroid, pixels
    y: int
    left: int
    right: int
    top: int
    bottom: int
    range: float   # metres to the puck's centre
    bearing: float # radians, robot frame, CCW (left) positive


@dataclass
class Blobfinder:
    width: int
    height: int
    blobs: List[Blob]  # nearest first

    @property
    def blobs_count(self) -> int:
        return len(self.blobs)


@dataclass
class Gps:
    x: float        # metres, world frame
    y: float
    heading: float  # radians, CCW from +x


@dataclass
class Gripper:
    state: PaddleState   # the paddles (Player's gripper state)
    lift: LiftState
    beams: int           # bit 0: the break-beam between the paddles is interrupted
    stored: int          # pucks held (0 or 1)

    @property
    def break_beam(self) -> bool:
        return bool(self.beams & 1)


@dataclass
class RangerBeam:
    x: float    # the beam's origin on the body, metres: x ahead of the centre
    y: float    # y to the left
    yaw: float  # its centre line, radians from the heading, CCW positive


@dataclass
class Ranger:
    """Player's ranger: a sonar or IR ring, or a fan; one range per beam (docs/DEVICES.md, "ranger")."""
    ranges: List[float]      # metres from each beam's origin; max_range: nothing seen
    beams: List[RangerBeam]  # each beam's pose on the body
    fov: float               # each beam's cone, radians
    min_range: float         # metres
    max_range: float

    @property
    def ranges_count(self) -> int:
        return len(self.ranges)


@dataclass
class BumperSegment:
    start: float   # the arc on the body's edge, radians CCW from the heading, from start ...
    end: float     # ... to end (> start)
    pressed: bool

    @property
    def bearing(self) -> float:
        return (self.start + self.end) / 2


@dataclass
class Bumper:
    """Player's bumper: contact switches on arcs of the body's edge (docs/DEVICES.md, "bumper")."""
    segments: List[BumperSegment]

    @property
    def pressed(self) -> bool:
        return any(s.pressed for s in self.segments)


@dataclass
class FiducialItem:
    """One target of a fiducial finder (Player's fiducial item), in the finder's frame; the C++ FiducialItemProxy."""
    id: int               # a beacon's id, or a robot's fiducial_id
    robot: bool           # False: a beacon
    range: float          # metres to the target's centre
    bearing: float        # radians, CCW (left) positive
    orientation: float    # a robot's heading relative to the finder's, radians; 0 for a beacon


@dataclass
class Fiducial:
    """A fiducial finder's reading (the C++ FiducialProxy; names without units, as Laser's and Ranger's)."""
    min_range: float      # metres
    max_range: float
    fov: float            # radians
    items: List[FiducialItem]  # nearest first


def _fiducial(f) -> Fiducial:
    return Fiducial(f.min_range_m, f.max_range_m, f.fov_rad, [
        FiducialItem(x.id, x.kind == fiducial_item_t.KIND_ROBOT, x.range_m, x.bearing_rad, x.orientation_rad)
        for x in f.items])


def _state(kind, value):
    """A wire state as its enum; a value the server never sends (a forged or garbled DATA) reads as MOVING."""
    try:
        return kind(value)
    except ValueError:
        return kind.MOVING


@dataclass
class Readings:
    step: int
    sim_time_s: float
    position2d: Position2d
    laser: Laser
    blobfinder: Blobfinder
    gps: Gps
    gripper: Gripper
    rangers: List[Ranger] = field(default_factory=list)  # the model's rangers, in its order (none: a study robot)
    bumpers: List[Bumper] = field(default_factory=list)  # the model's bumpers, in its order
    fiducials: List[Fiducial] = field(default_factory=list)  # the model's fiducial finders, in its order

    @staticmethod
    def from_wire(m: robot_data_t) -> "Readings":
        p, l, b, g, gr = m.position2d, m.laser, m.blobfinder, m.gps, m.gripper
        return Readings(
            step=m.header.step,
            sim_time_s=m.sim_time_s,
            position2d=Position2d(p.px_m, p.py_m, p.pa_rad, p.vx_mps, p.vy_mps, p.va_radps, bool(p.stall)),
            laser=Laser(list(l.ranges_m), l.min_angle_rad, l.max_angle_rad, l.resolution_rad, l.max_range_m),
            blobfinder=Blobfinder(b.width, b.height, [
                Blob(x.id, x.color & 0xFFFFFF, x.area, x.x, x.y, x.left, x.right, x.top, x.bottom, x.range_m, x.bearing_rad)
                for x in b.blobs]),
            gps=Gps(g.x_m, g.y_m, g.heading_rad),
            gripper=Gripper(_state(PaddleState, gr.paddles), _state(LiftState, gr.lift), gr.beams, gr.stored),
            rangers=[Ranger(list(x.ranges_m), [RangerBeam(bx, by, byaw) for bx, by, byaw in zip(x.beam_x_m, x.beam_y_m, x.beam_yaw_rad)],
                            x.fov_rad, x.min_range_m, x.max_range_m) for x in m.rangers],
            bumpers=[Bumper([BumperSegment(a, e, bool(p)) for a, e, p in zip(x.start_rad, x.end_rad, x.pressed)]) for x in m.bumpers],
            fiducials=[_fiducial(f) for f in m.fiducials],
        )


@dataclass
class Command:
    """What a robot does for one step: Player's position2d SetSpeed(vx, va) and a gripper action."""
    vx: float = 0.0                          # forward speed, m/s (held until the next command)
    va: float = 0.0                          # turn rate, rad/s, CCW positive
    gripper: GripperAction = GripperAction.NONE
    behaviour: str = ""                      # a name for the trial's record (results.json robots[].behaviours)


@dataclass
class Home:
    """The home region from the attach reply, world frame, metres."""
    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def contains(self, x: float, y: float) -> bool:
        return self.x_min <= x <= self.x_max and self.y_min <= y <= self.y_max


@dataclass
class Attachment:
    """What the server said when it accepted the attach."""
    trial_id: int
    first_step: int       # the step of the first DATA of this attachment
    lockstep: bool
    time_step_s: float
    home: Home
    extra: dict = field(default_factory=dict)
