"""Load the packaged PA10-7C, place its base in the world, and query kinematics and
dynamics — the same steps as examples/01_robot_model.cpp."""
import numpy as np

import surfctl

model = surfctl.pa10(tool_offset=(0.0, 0.0, 0.1))
base = np.eye(4)
base[:3, 3] = (0.0, -0.8, -0.5)
model.base_placement = base

q = np.array([0.0, 0.5, 0.0, 1.0, 0.0, 0.8, 0.0])
tool = model.forward_kinematics(q)
J = model.jacobian(q)
M = model.mass_matrix(q)
G = model.gravity(q)

print(f"{model.name}: {model.dof} joints, moving mass {model.moving_mass:.2f} kg")
print("tool point (world):", tool[:3, 3])
print("gravity torque:    ", G)
print("M(q) diagonal:     ", np.diag(M))
print("|J| (Frobenius):   ", np.linalg.norm(J))
