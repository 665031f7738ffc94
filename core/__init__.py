"""The foundation every stage stands on: errors, meshes and the CSG kernel's adapter,
arcs, the part record, output folders, interrupts and worker processes.  It imports
no stage, so that every stage may import it."""
