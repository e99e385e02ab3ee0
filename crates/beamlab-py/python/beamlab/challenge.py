"""The teacher's side of a class of mystery beams: ``grade`` scores every
submission on the hidden beams of the teacher's folder, as ``beamlab
challenge grade`` does. The students' side (exam files, submissions) is
the command line's and the sandbox's only."""

from ._beamlab import Grades, grade

__all__ = ["Grades", "grade"]
