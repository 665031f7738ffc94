"""Files for the shop and for simulators: STL, 3MF, GLB, DXF, tables, pictures, the report, collision model.

Each exporter is a function from the build (or a part of it) to bytes with its
units stated; `outputs.write_outputs` writes them all atomically.
"""
