"""What to run and with which parameters: scenarios (the paper's two, and any other), and the
design step that sizes the controllers' scales from the robot and the control loop.
"""
