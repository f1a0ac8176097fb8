"""Analyses of whole studies: ensembles, the parameter map, speed/accuracy, tension, plates, scenes."""
