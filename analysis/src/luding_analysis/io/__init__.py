"""Reading and writing files: thermo logs, dumps, run folders, provenance, CSV tables, meshes."""
