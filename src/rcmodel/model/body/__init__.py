"""The body and the chair: the physics both model families share.

Kinematics, strength, hand force, resistance, wheelie.
"""
