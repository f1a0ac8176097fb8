"""The physics read off runs: e(p) curves, Bauer fits, structure, stability limits, statistics."""
