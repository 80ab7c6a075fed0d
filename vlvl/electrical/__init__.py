"""Electrical domain (MSL Modelica.Electrical): analog circuits with connector ``Pin(v, i)``."""
