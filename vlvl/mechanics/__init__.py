"""1-D mechanics: translational and rotational domains (MSL Mechanics.Translational/Rotational)."""
