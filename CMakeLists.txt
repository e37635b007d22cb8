# cfm — Cohesive Fragment Model solver.
cmake_minimum_required(VERSION 3.18)
project(cfm LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -fno-math-errno lets sqrt in the law vectorise, -fno-trapping-math lets GCC
# if-convert the law's comparisons (cfm never enables floating-point traps; results
# are unchanged). No -ffast-math: IEEE semantics and the NaN checks stay valid.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=native -fno-math-errno -fno-trapping-math -DNDEBUG -g")
# -fopenmp-simd: the "#pragma omp simd" of the hot loops, without an OpenMP runtime.
add_compile_options(-Wall -Wextra -fopenmp-simd)

find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II)
include(${DEAL_II_TARGET_CONFIG}) # defines the imported deal.ii target
find_package(GTest REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(OpenMP REQUIRED COMPONENTS CXX) # the thread limit of ranks sharing a machine (main.cc)
find_library(MUPARSER_LIBRARY muparser REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_package(ZLIB REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_path(EIGEN_INCLUDE_DIR Eigen/Sparse PATH_SUFFIXES eigen3 REQUIRED)
# Parallel HDF5 (field frames written by every rank at once): Debian's OpenMPI
# build, the one deal.II links.
find_path(HDF5_MPI_INCLUDE_DIR hdf5.h PATHS /usr/include/hdf5/openmpi NO_DEFAULT_PATH REQUIRED)
find_library(HDF5_MPI_LIBRARY hdf5 PATHS /usr/lib/x86_64-linux-gnu/hdf5/openmpi NO_DEFAULT_PATH REQUIRED)

# The core: no deal.II header in these sources (fast to compile, hot loop inside).
add_library(cfm_core STATIC
  source/calibration/design.cc
  source/calibration/calibrate.cc
  source/calibration/run_queue.cc
  source/laws/cfm_law.cc
  source/laws/mixed_mode_potential.cc
  source/laws/micro_parameters.cc
  source/laws/registry.cc
  source/laws/rate_step_check.cc
  source/mesh/broadcast.cc
  source/mesh/gmsh_reader.cc
  source/mesh/gmsh_session.cc
  source/mesh/orientation.cc
  source/mesh/pieces.cc
  source/model/model.cc
  source/model/fields.cc
  source/dynamics/static_solver.cc
  source/dynamics/prestress.cc
  source/dynamics/parallel.cc
  source/dynamics/expression.cc
  source/dynamics/explicit_solver.cc
  source/dynamics/energy_locator.cc
  source/dynamics/contact.cc
  source/io/checks.cc
  source/io/probes.cc
  source/io/output.cc
  source/io/hdf5_output.cc
  source/io/checkpoint_file.cc
  source/io/picture.cc
  source/io/plot.cc
  source/mesh/packing.cc
  source/mesh/particles.cc
  source/scenes/report.cc
  source/scenes/r1_mode_one_plate.cc
  source/scenes/r2_particles.cc
  source/scenes/r5_joint_shear.cc
  source/scenes/r6_pmma_strip.cc
  source/monitors/registry.cc)
target_include_directories(cfm_core PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_include_directories(cfm_core SYSTEM PRIVATE ${EIGEN_INCLUDE_DIR} ${CHOLMOD_INCLUDE_DIR})
set_source_files_properties(source/io/hdf5_output.cc source/io/checkpoint_file.cc PROPERTIES INCLUDE_DIRECTORIES ${HDF5_MPI_INCLUDE_DIR})
# Eigen's AVX-512 paths trip a false positive of GCC 12.
set_source_files_properties(source/dynamics/static_solver.cc PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# No fused multiply-adds in the time loop: GCC contracts a*b + c differently in a
# vectorised loop's body and its remainder, so a point's forces depended on where
# its edge fell in a block, and blocks start elsewhere on 2 ranks (mpi_vibration:
# 1 and 2 ranks 4e-10 apart). Measured cost: none within the bench's noise
# (doc/performance.md "Interface pass").
set_source_files_properties(source/dynamics/explicit_solver.cc PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(cfm_core PUBLIC ${MUPARSER_LIBRARY} ${CHOLMOD_LIBRARY} ${GMSH_LIBRARY} ${HDF5_MPI_LIBRARY} MPI::MPI_CXX ZLIB::ZLIB)
# What the core calls of deal.II: the static solve's Trilinos path and a per-rank
# model's exchanges (Utilities::MPI::Partitioner). deal.II units of their own,
# which need nothing of the core (plain arrays and the model's header in).
add_library(cfm_dealii STATIC source/dynamics/trilinos_solve.cc source/dynamics/halo_exchange.cc)
target_include_directories(cfm_dealii PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_include_directories(cfm_dealii SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(cfm_dealii PUBLIC ${DEAL_II_TARGET_RELEASE} MPI::MPI_CXX)
target_link_libraries(cfm_core PUBLIC cfm_dealii)

# The mesh distributed through deal.II (fully distributed triangulation, METIS):
# a deal.II unit of its own, linked where a run distributes its mesh.
add_library(cfm_distributed STATIC source/mesh/distributed.cc source/model/distributed_model.cc)
target_include_directories(cfm_distributed SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(cfm_distributed PUBLIC cfm_core ${DEAL_II_TARGET_RELEASE})

# The parameter file, through deal.II's ParameterHandler (one deal.II unit).
add_library(cfm_input STATIC source/io/scene.cc source/calibration/plan.cc)
target_include_directories(cfm_input SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
target_link_libraries(cfm_input PUBLIC cfm_core ${DEAL_II_TARGET_RELEASE})

# Interface laws register themselves at static initialisation (laws/law.h), as the
# monitors below: an object library linked into every executable.
add_library(cfm_laws OBJECT
  source/laws/rate_independent.cc
  source/laws/elastic.cc
  source/laws/rate_dependent.cc
  source/laws/bilinear.cc)
target_link_libraries(cfm_laws PUBLIC cfm_core)

# Monitors register themselves at static initialisation: an object library, linked
# directly into each executable that runs scenes (a static archive would drop them).
add_library(cfm_monitors OBJECT
  source/monitors/energy.cc
  source/monitors/boundary_forces.cc
  source/monitors/tool_forces.cc
  source/monitors/failure_modes.cc
  source/monitors/fragments.cc
  source/monitors/brazilian.cc
  source/monitors/compression.cc
  source/monitors/joint_shear.cc
  source/monitors/quasi_static.cc
  source/monitors/law_fields.cc
  source/monitors/crack_tip.cc)
target_link_libraries(cfm_monitors PUBLIC cfm_core)

add_executable(cfm-solver source/app/main.cc source/app/bench.cc source/app/params.cc source/app/law_tool.cc)
target_link_libraries(cfm-solver PRIVATE cfm_input cfm_distributed cfm_monitors cfm_laws OpenMP::OpenMP_CXX)

enable_testing()
add_subdirectory(tests)

# Diagnostic: per-state energy audit of a scene's interface points (not run by CI).
add_executable(cfm-energy-audit EXCLUDE_FROM_ALL benchmarks/energy_audit.cc)
target_link_libraries(cfm-energy-audit PRIVATE cfm_input cfm_monitors cfm_laws)
