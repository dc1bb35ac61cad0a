# io: RAII layer over the HDF5 C API.
shearagg_add_module(io SOURCES h5.cpp DEPS shearagg_core HDF5::HDF5)
