"""The C++ core's Python faces: its enums as IntEnums, the shipped robot and data files, B-spline fitting."""
