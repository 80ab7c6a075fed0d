"""3-D multibody mechanics (MSL ``Modelica.Mechanics.MultiBody``): connector ``Frame``, ``World``,
parts, joints, forces and sensors. Formulation and measurements: ``docs/multibody.md``."""
from .frames import Frame, Frame_a, Frame_b, Frame_resolve
from .world import World
from .parts import (Body, BodyBox, BodyCylinder, BodyShape, CustomBody, Fixed, FixedRotation, FixedTranslation,
                    Mounting1D)
from .joints import (CutJoint, FreeMotion, JointRRP, JointRRR, JointSSP, JointUSP, JointUSR, Prismatic, Revolute,
                     Spherical, Universal, UniversalSpherical)
from .forces import Damper, ForceAndTorque, Spring, SpringDamper, VectorConstant, WorldForce, WorldTorque
from .sensors import (AbsoluteAngularVelocity, AbsolutePosition, AbsoluteQuaternion, AbsoluteVelocity,
                      RelativeAngularVelocity, RelativePosition, RelativeVelocity)

__all__ = ["Frame", "Frame_a", "Frame_b", "Frame_resolve", "World", "Body", "BodyBox", "BodyCylinder",
           "BodyShape", "CustomBody", "Fixed", "FixedRotation", "FixedTranslation", "Mounting1D", "FreeMotion",
           "Prismatic", "Revolute", "Spherical", "Universal", "CutJoint", "JointRRP", "JointRRR", "JointSSP", "JointUSP", "JointUSR",
           "UniversalSpherical", "Damper", "ForceAndTorque", "Spring", "SpringDamper", "VectorConstant",
           "WorldForce", "WorldTorque", "AbsoluteAngularVelocity", "AbsolutePosition", "AbsoluteQuaternion",
           "AbsoluteVelocity", "RelativeAngularVelocity", "RelativePosition", "RelativeVelocity"]
