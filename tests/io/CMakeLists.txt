# The io layer (src/io): numeric tables with file:line errors, the mesh
# reader (STL, OBJ), the HDF5 writer.
sidcar_test(table_file_test sidcar_io)
sidcar_test(mesh_file_test sidcar_io)
sidcar_test(format_g9_test sidcar_io)
# The HDF5 writer, read back through HDF5's C API (bit-exact values).
sidcar_test(hdf5_writer_test sidcar_io HDF5::HDF5)
