cmake_minimum_required(VERSION 3.22)
project(peel VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Curve reconstruction from planar point clouds (Peeling the Longest)")
include(GNUInstallDirs)

# ---- options (all prefixed PEEL_, echoed below) ------------------------------
option(PEEL_BUILD_TESTS "Build the Catch2 test suite" ON)
option(PEEL_BUILD_BENCH "Build the benchmark drivers in bench/" ON)
option(PEEL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(PEEL_WITH_GDAL "Write GIS formats (GeoPackage, Shapefile, FlatGeobuf, any OGR driver) through GDAL when it is found" ON)
option(PEEL_WITH_PNG "Write .png pictures through libpng when it is found" ON)
option(PEEL_WITH_PYTHON "Build the Python module peel (pybind11, NumPy) into build/python when they are found" ON)
option(PEEL_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang; instruments the whole build)" OFF)
option(PEEL_WITH_MPI "Build peel-mpi, the streaming path across MPI ranks, when MPI is found" ON)
foreach(opt PEEL_BUILD_TESTS PEEL_BUILD_BENCH PEEL_WARNINGS_AS_ERRORS PEEL_WITH_GDAL PEEL_WITH_PNG PEEL_WITH_PYTHON PEEL_BUILD_FUZZERS PEEL_WITH_MPI)
  message(STATUS "${opt}: ${${opt}}")
endforeach()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
message(STATUS "CMAKE_BUILD_TYPE: ${CMAKE_BUILD_TYPE}")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# ---- fuzzing: every target gets coverage feedback and ASan + UBSan -----------
if(PEEL_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PEEL_BUILD_FUZZERS needs clang++ (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (Debian 12 packages, see tools/setup.sh) -------------------
find_package(CGAL REQUIRED)
find_package(TBB REQUIRED)
find_package(FastFloat REQUIRED)
find_package(flann REQUIRED)
# FLANN's headers call LZ4 (index serialisation) but its CMake targets do not say so.
find_library(PEEL_LZ4_LIBRARY lz4 REQUIRED)
# The Python module is Debian's python3 (where python3-numpy lives), whatever python3 is first on PATH.
set(PEEL_PYTHON_FOUND FALSE)
if(PEEL_WITH_PYTHON AND NOT PEEL_BUILD_FUZZERS)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    set(PEEL_PYTHON_FOUND TRUE)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the static libraries go into the module
  endif()
endif()

# ---- warnings live on a private interface target -----------------------------
add_library(peel_warnings INTERFACE)
target_compile_options(peel_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<CXX_COMPILER_ID:Clang>:-Wcomma> $<$<BOOL:${PEEL_WARNINGS_AS_ERRORS}>:-Werror>)

# ---- peel::engine : the algorithm ---------------------------------------------
add_library(peel_engine STATIC
  engine/points/dedup.cpp
  engine/tile/grid.cpp
  engine/triangulate/global_dt.cpp
  engine/triangulate/hull.cpp
  engine/triangulate/certified_tile.cpp
  engine/triangulate/tile_triangulation.cpp
  engine/prune/degree_constraint.cpp
  engine/prune/edge_sort.cpp
  engine/noise/point_index.cpp
  engine/noise/centres.cpp
  engine/noise/refine.cpp
  engine/crossings/restore.cpp
  engine/curves/assemble.cpp
  engine/curves/chains.cpp
  engine/curves/faces.cpp
  engine/curves/nesting.cpp
  engine/curves/measure.cpp
  engine/geometry/orientation.cpp
  engine/pipeline/global.cpp
  engine/pipeline/tiled.cpp
  engine/pipeline/mu_stage.cpp
  engine/pipeline/outliers.cpp
  engine/pipeline/path.cpp
  engine/pipeline/reconstruct.cpp
  engine/stream/spill.cpp
  engine/stream/window.cpp
  engine/stream/curve_pieces.cpp
  engine/stream/curve_store.cpp
  engine/stream/curve_feed.cpp
  engine/stream/blocks.cpp
  engine/stream/hull_candidates.cpp
  engine/stream/edge_runs.cpp
  engine/stream/cross_choices.cpp
  engine/stream/block_peel.cpp
  engine/stream/stream.cpp)
add_library(peel::engine ALIAS peel_engine)
set_target_properties(peel_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME peel_engine)
target_include_directories(peel_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/engine/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The edge order (engine/geometry/edge_order.hpp, inline) must be bit-identical
# wherever it is compiled: no fused multiply-add. Private to the engine and the
# tests that include engine internals; nothing that links peel inherits it.
add_library(peel_exact_fp INTERFACE)
target_compile_options(peel_exact_fp INTERFACE -ffp-contract=off)
target_link_libraries(peel_engine PRIVATE CGAL::CGAL TBB::tbb flann::flann_cpp ${PEEL_LZ4_LIBRARY}
  $<BUILD_INTERFACE:peel_warnings> $<BUILD_INTERFACE:peel_exact_fp>)

# ---- peel::io : readers and writers ----------------------------------------------
add_library(peel_io STATIC
  io/spool/spool.cpp
  io/read/file_data.cpp
  io/read/text_reader.cpp
  io/read/edge_reader.cpp
  io/read/ply_format.cpp
  io/read/ply_reader.cpp
  io/read/ply_pieces.cpp
  io/read/las_reader.cpp
  io/read/npy_reader.cpp
  io/read/read_points.cpp
  io/read/point_stream.cpp
  io/write/atomic_file.cpp
  io/write/format.cpp
  io/write/write_edges.cpp
  io/write/write_geojson.cpp
  io/write/write_wkt.cpp
  io/write/write_csv.cpp
  io/write/write_svg.cpp
  io/write/raster.cpp
  io/write/write_simplified.cpp
  io/write/write_geojsonl.cpp
  io/write/write_obj.cpp
  io/write/write_ply.cpp
  io/write/write_streamed.cpp)
add_library(peel::io ALIAS peel_io)
# GIS outputs (.gpkg, .shp, .fgb, ogr:DRIVER) and --crs through GDAL, in one translation unit.
if(PEEL_WITH_GDAL)
  find_package(GDAL CONFIG QUIET)
  if(NOT GDAL_FOUND)
    find_package(GDAL QUIET)
  endif()
endif()
# Builds with_source into peel::io and links target when found is true, else
# without_source (whose every use says what is missing); sets linked_var and
# echoes what the build has or leaves out.
function(peel_io_optional found target with_source without_source linked_var has_message missing_message)
  if(found)
    target_sources(peel_io PRIVATE ${with_source})
    target_link_libraries(peel_io PRIVATE ${target})
    set(${linked_var} TRUE PARENT_SCOPE)
    message(STATUS "peel: ${has_message}")
  else()
    target_sources(peel_io PRIVATE ${without_source})
    set(${linked_var} FALSE PARENT_SCOPE)
    message(STATUS "peel: ${missing_message}")
  endif()
endfunction()
set(peel_gdal_usable FALSE)
if(PEEL_WITH_GDAL AND GDAL_FOUND)
  set(peel_gdal_usable TRUE)
endif()
peel_io_optional(${peel_gdal_usable} GDAL::GDAL io/gis/ogr_output.cpp io/gis/ogr_missing.cpp PEEL_GDAL_LINKED
  "GIS outputs through GDAL ${GDAL_VERSION}"
  "GIS outputs left out (no GDAL; install libgdal-dev): .gpkg, .shp, .fgb, ogr:DRIVER, --crs")
# .png pictures through libpng; without it the format says so.
if(PEEL_WITH_PNG)
  find_package(PNG QUIET)
endif()
set(peel_png_usable FALSE)
if(PEEL_WITH_PNG AND PNG_FOUND)
  set(peel_png_usable TRUE)
endif()
peel_io_optional(${peel_png_usable} PNG::PNG io/write/write_png.cpp io/write/png_missing.cpp PEEL_PNG_LINKED
  ".png pictures through libpng ${PNG_VERSION_STRING}" ".png pictures left out (no libpng; install libpng-dev)")
set_target_properties(peel_io PROPERTIES EXPORT_NAME io OUTPUT_NAME peel_io)
target_include_directories(peel_io
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io)
target_link_libraries(peel_io PUBLIC peel::engine
  PRIVATE TBB::tbb $<BUILD_INTERFACE:FastFloat::fast_float> $<BUILD_INTERFACE:peel_warnings>)

# ---- peel::generate : synthetic scenes with ground truth ---------------------------
add_library(peel_generate STATIC
  tools/generate/scenes.cpp
  tools/generate/shapes.cpp
  tools/generate/cell_shapes.cpp
  tools/generate/layout.cpp
  tools/generate/sampling.cpp
  tools/generate/open_ends.cpp
  tools/generate/sink.cpp
  tools/generate/lattice.cpp
  tools/generate/write_points.cpp)
add_library(peel::generate ALIAS peel_generate)
set_target_properties(peel_generate PROPERTIES EXPORT_NAME generate OUTPUT_NAME peel_generate)
target_include_directories(peel_generate
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/tools/generate/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(peel_generate PUBLIC peel::engine PRIVATE $<BUILD_INTERFACE:peel_warnings>)

# ---- peel::evaluate : quality metrics against ground truth (no CGAL) -----------------
add_library(peel_evaluate STATIC tools/evaluate/metrics.cpp tools/evaluate/topology.cpp tools/evaluate/rings.cpp
            tools/evaluate/segment_grid.cpp)
add_library(peel::evaluate ALIAS peel_evaluate)
set_target_properties(peel_evaluate PROPERTIES EXPORT_NAME evaluate OUTPUT_NAME peel_evaluate)
target_include_directories(peel_evaluate
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/tools/evaluate/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(peel_evaluate PUBLIC peel::engine PRIVATE $<BUILD_INTERFACE:peel_warnings>)

# ---- the peel command line program ------------------------------------------------
# ---- the command line's options and report, shared with the Python module --------
add_library(peel_cli STATIC tools/peel/options.cpp tools/peel/report.cpp)
target_include_directories(peel_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools/peel)
target_link_libraries(peel_cli PUBLIC peel::engine PRIVATE peel::io peel_warnings)  # io: --size's limits

add_executable(peel tools/peel/main.cpp tools/peel/outputs.cpp tools/peel/batch.cpp tools/peel/evaluate.cpp
  tools/peel/huge_pages.cpp tools/peel/progress.cpp)
target_link_libraries(peel PRIVATE peel_cli peel::engine peel::io peel::generate peel::evaluate peel_warnings)

# ---- the Python module `peel` (python/module.cpp) -----------------------------------
if(PEEL_PYTHON_FOUND)
  pybind11_add_module(peel_python MODULE python/module.cpp)
  set_target_properties(peel_python PROPERTIES OUTPUT_NAME peel LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
  target_link_libraries(peel_python PRIVATE peel_cli peel::engine peel::io peel::generate peel::evaluate peel_warnings)
  set(PEEL_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
      "where cmake --install puts the Python module, under the install prefix")
  install(TARGETS peel_python LIBRARY DESTINATION ${PEEL_PYTHON_INSTALL_DIR})
  message(STATUS "peel: Python module for ${Python3_EXECUTABLE} (NumPy ${Python3_NumPy_VERSION}) in build/python")
else()
  message(STATUS "peel: Python module left out (needs python3-dev, pybind11-dev and python3-numpy)")
endif()
target_compile_definitions(peel PRIVATE PEEL_VERSION="${PROJECT_VERSION}")

# ---- peel-mpi: the streaming path across MPI ranks (docs/mpi.md) ------------------
# MPI is called in engine/mpi/stream_ranks.cpp only; its header names no MPI type.
set(PEEL_MPI_FOUND FALSE)
if(PEEL_WITH_MPI AND NOT PEEL_BUILD_FUZZERS)
  find_package(MPI COMPONENTS CXX QUIET)
  if(MPI_CXX_FOUND)
    set(PEEL_MPI_FOUND TRUE)
  endif()
endif()
if(PEEL_MPI_FOUND)
  add_library(peel_mpi STATIC engine/mpi/stream_ranks.cpp)
  target_include_directories(peel_mpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(peel_mpi PUBLIC peel::engine PRIVATE MPI::MPI_CXX TBB::tbb peel_warnings peel_exact_fp)
  add_executable(peel-mpi tools/peel-mpi/main.cpp tools/peel/outputs.cpp tools/peel/progress.cpp)
  target_link_libraries(peel-mpi PRIVATE peel_mpi peel_cli peel::engine peel::io peel_warnings)
  install(TARGETS peel-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  message(STATUS "peel: peel-mpi through MPI ${MPI_CXX_VERSION} (${MPIEXEC_EXECUTABLE})")
elseif(NOT PEEL_WITH_MPI)
  message(STATUS "peel: peel-mpi left out (PEEL_WITH_MPI is OFF)")
else()
  message(STATUS "peel: peel-mpi left out (no MPI; install libopenmpi-dev and openmpi-bin)")
endif()

# ---- tests and benchmarks ---------------------------------------------------------
if(PEEL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PEEL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PEEL_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# ---- install(EXPORT): peel is a CMake package -----------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS peel_engine peel_io peel_generate peel_evaluate EXPORT peelTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS peel RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY engine/include/ io/include/ tools/generate/include/ tools/evaluate/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT peelTargets NAMESPACE peel:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/peel)
configure_package_config_file(cmake/peelConfig.cmake.in ${CMAKE_BINARY_DIR}/peelConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/peel)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/peelConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/peelConfig.cmake ${CMAKE_BINARY_DIR}/peelConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/peel)
