"""robobasis.adapters: the built-in robot plugins."""
