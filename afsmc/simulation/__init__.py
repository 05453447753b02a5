"""The closed loop: plants (Pinocchio or MuJoCo), the digital loop between plant and controller,
the fixed-step simulator, and the result it returns.
"""
