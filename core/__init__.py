"""robobasis.core: frames, kinematics, IK, DH->URDF, executors, plugins."""
