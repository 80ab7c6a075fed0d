"""Vehicles (paper package #1): ``GenericVehicle`` and the vehicles built on it (``Callisto``)."""
from .interfaces import (ContactContract, LegsContract, NoContact, NoLegs, NoTvc, TvcContract)
from .dry_body import DryBody
from .generic_vehicle import FrameForce, GenericVehicle
from .callisto import Callisto

__all__ = ["ContactContract", "LegsContract", "NoContact", "NoLegs", "NoTvc", "TvcContract", "DryBody",
           "FrameForce", "GenericVehicle", "Callisto"]
