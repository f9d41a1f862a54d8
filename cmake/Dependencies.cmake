# All third-party libraries, found the way ../shared/BUILD-NOTES.md records for Debian 12.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(Catch2 REQUIRED)
# The BLAS under CHOLMOD's supernodes and UMFPACK's fronts: OpenBLAS, single-threaded
# (libopenblas-serial-dev; the OpenMP team of the FEM and DEM owns the cores). Named here, before
# Ceres's FindSuiteSparse looks for any BLAS, so that the build does not take whichever it finds
# first: Debian's ATLAS is a generic build, slower under the belt's factorisations
# (bench/RESULTS.md "the belt's factorisations: OpenBLAS and the orderings").
set(BLA_VENDOR OpenBLAS)
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
find_package(Ceres REQUIRED)
# Debian's Ceres target names the BLAS and LAPACK it was built with by path, ATLAS's libf77blas
# and libatlas among them. Loaded by every binary ahead of CHOLMOD's libblas.so.3, ATLAS would
# take CHOLMOD's and UMFPACK's BLAS calls at run time whatever the system's BLAS: replace those
# paths by the BLAS and LAPACK found above.
get_target_property(_ceres_links Ceres::ceres INTERFACE_LINK_LIBRARIES)
list(FILTER _ceres_links EXCLUDE REGEX "/lib(lapack|blas|f77blas|cblas|atlas)\\.so$")
list(APPEND _ceres_links LAPACK::LAPACK BLAS::BLAS)
set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${_ceres_links}")
find_package(NLopt REQUIRED)
# MPI is optional (batch/ then runs every batch in one process); scripts/install_packages.sh
# installs Open MPI so that CI builds and tests the distributed path.
option(BELTLAB_MPI "spread batches of runs over MPI ranks (needs MPI::MPI_CXX)" ON)
if(BELTLAB_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "beltlab: MPI ${MPI_CXX_VERSION} found, batches can run under mpirun")
else()
  message(STATUS "beltlab: no MPI, batches run in one process")
endif()

# SuiteSparse 5.12 ships no CMake config: CHOLMOD and UMFPACK are found by hand.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_library(AMD_LIBRARY amd REQUIRED)
find_library(COLAMD_LIBRARY colamd REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(beltlab_suitesparse INTERFACE)
target_include_directories(beltlab_suitesparse INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(beltlab_suitesparse INTERFACE ${CHOLMOD_LIBRARY} ${UMFPACK_LIBRARY}
  ${AMD_LIBRARY} ${COLAMD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

add_library(beltlab_hdf5 INTERFACE)
target_include_directories(beltlab_hdf5 INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(beltlab_hdf5 INTERFACE ${HDF5_LIBRARIES})
target_compile_definitions(beltlab_hdf5 INTERFACE ${HDF5_DEFINITIONS})
