"""troupe-client: robots for the troupe simulator, in Python (docs/PYTHON.md)."""
from .auth import read_secret, sign
from .devices import (Attachment, Blob, Blobfinder, Command, Gps, Gripper, GripperAction, Home, Laser, LiftState,
                      PaddleState, Position2d, Readings)
from .devices import Bumper, BumperSegment, Ranger, RangerBeam
from .devices import Fiducial, FiducialItem
from .robot import EXIT_OK, EXIT_REFUSED, EXIT_SERVER_GONE, Robot, data_lane_url
from .supervisor import Supervisor

__all__ = ["Attachment", "Blob", "Blobfinder", "Command", "Gps", "Gripper", "GripperAction", "Home", "Laser", "LiftState",
           "PaddleState", "Position2d", "Readings", "Robot", "Supervisor", "data_lane_url", "read_secret", "sign",
           "EXIT_OK", "EXIT_REFUSED", "EXIT_SERVER_GONE"]
__all__ += ["Bumper", "BumperSegment", "Ranger", "RangerBeam"]
__all__ += ["Fiducial", "FiducialItem"]
