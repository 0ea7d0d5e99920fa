"""robobasis.benchmarks: the performance benchmark behind `robobasis bench`."""
