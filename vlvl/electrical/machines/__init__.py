"""Electrical machines (MSL Modelica.Electrical.Machines): space phasors, PMSM in dq form, sensors.

Space phasors are amplitude-invariant (factor 2/m, peak values), as in MSL. MSL's machine
variable ``is`` (a Python keyword) is declared under that name: read it in equations with
``getattr(smpm, "is")`` and in results as ``res["smpm.is[1]"]``.
"""
from .spacephasors import (FromPolar, FromSpacePhasor, Rotator, ToPolar, ToSpacePhasor, clarke,
                           from_space_phasor, inverse_park, inverse_transformation, orientation, park,
                           polar_angle, rotate, rotation_matrix, to_space_phasor, transformation_matrix)
from .utilities import DQToThreePhase, TerminalBox
from .sensors import HallSensor, RotorAngleSensor
from .synchronous import SM_PermanentMagnet, SM_PermanentMagnetData

__all__ = ["ToSpacePhasor", "FromSpacePhasor", "Rotator", "ToPolar", "FromPolar", "clarke", "park",
           "inverse_park", "to_space_phasor", "from_space_phasor", "rotate", "rotation_matrix",
           "transformation_matrix", "inverse_transformation", "orientation", "polar_angle",
           "DQToThreePhase", "TerminalBox", "HallSensor", "RotorAngleSensor", "SM_PermanentMagnet",
           "SM_PermanentMagnetData"]
