# The io layer (src/io): numeric tables with file:line errors, the mesh
# reader (STL, OBJ).
sidcar_test(table_file_test sidcar_io)
sidcar_test(mesh_file_test sidcar_io)
sidcar_test(format_g9_test sidcar_io)
