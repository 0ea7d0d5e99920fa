"""robobasis.behaviors: robot-independent basis behaviors."""
