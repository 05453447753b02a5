"""The robot and its world: dynamics from a URDF (Pinocchio), robots by name, model mismatch,
friction and disturbance models, desired trajectories and the paper's motions fitted to a robot.
"""
