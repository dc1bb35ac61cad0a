# io: RAII layer over the HDF5 C API.
#
# Debian's shared libhdf5 pulls in libcurl, GnuTLS, Kerberos, LDAP ... (~35 shared
# libraries, for the read-only S3 driver that shearagg never uses): loading them costs
# ~15 ms per process, which is most of a Monte Carlo event's bookkeeping. The static
# libhdf5.a links without them (the S3 driver is only pulled in when referenced), so it
# is used when present (docs/performance.md).
option(SHEARAGG_STATIC_HDF5 "Link the static HDF5 library when it is available" ON)
set(SHEARAGG_HDF5_LINK HDF5::HDF5)
if(SHEARAGG_STATIC_HDF5)
  list(GET HDF5_C_LIBRARIES 0 hdf5_first)
  get_filename_component(hdf5_dir "${hdf5_first}" DIRECTORY)
  find_library(HDF5_STATIC_LIB NAMES libhdf5.a PATHS "${hdf5_dir}" NO_DEFAULT_PATH)
  find_library(SZ_LIB NAMES sz)
  find_library(Z_LIB NAMES z)
  if(HDF5_STATIC_LIB AND SZ_LIB AND Z_LIB)
    message(STATUS "shearagg: static HDF5 ${HDF5_STATIC_LIB}")
    add_library(shearagg_hdf5_static INTERFACE)
    target_include_directories(shearagg_hdf5_static INTERFACE ${HDF5_INCLUDE_DIRS})
    target_link_libraries(shearagg_hdf5_static INTERFACE ${HDF5_STATIC_LIB} ${SZ_LIB} ${Z_LIB} ${CMAKE_DL_LIBS} m Threads::Threads)
    set(SHEARAGG_HDF5_LINK shearagg_hdf5_static)
  endif()
endif()
shearagg_add_module(io SOURCES h5.cpp DEPS shearagg_core ${SHEARAGG_HDF5_LINK})
