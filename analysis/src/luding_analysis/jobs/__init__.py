"""Running decks and keeping their results: the runner, launching LAMMPS, reducing runs."""
