find_package(Catch2 REQUIRED)
include(Catch)

# One test executable per area; each links only what it exercises.
function(peel_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain peel_warnings peel_exact_fp ${PEEL_TEST_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    PEEL_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    PEEL_BINARY="$<TARGET_FILE:peel>"
    PEEL_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  catch_discover_tests(${name} PROPERTIES TIMEOUT 900)
endfunction()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)
set(PEEL_TEST_LIBS peel::io peel::engine peel::generate)
peel_add_test(test_text_reader test_text_reader.cpp test_support.cpp)
peel_add_test(test_readers test_readers.cpp test_support.cpp binary_fixtures.cpp)
peel_add_test(test_writers test_writers.cpp test_support.cpp json_check.cpp xml_check.cpp)
# The JSON and XML checkers the writer tests read their output with, tested themselves.
peel_add_test(test_checkers test_checkers.cpp test_support.cpp json_check.cpp xml_check.cpp)
# test_writers checks the .ply header function for counts no test could write, an io-internal header.
target_include_directories(test_writers PRIVATE ${CMAKE_SOURCE_DIR})
peel_add_test(test_generate test_generate.cpp)
peel_add_test(test_engine test_engine.cpp test_support.cpp)
peel_add_test(test_tiled test_tiled.cpp test_support.cpp)
peel_add_test(test_tile_triangulation test_tile_triangulation.cpp test_support.cpp)
# test_tile_triangulation checks the tiles' triangulation itself, an engine-internal header.
target_include_directories(test_tile_triangulation PRIVATE ${CMAKE_SOURCE_DIR})
peel_add_test(test_block_cache test_block_cache.cpp)
# test_block_cache checks the peel program's allocator cache, a header of the program's own.
target_include_directories(test_block_cache PRIVATE ${CMAKE_SOURCE_DIR})
peel_add_test(test_edge_sort test_edge_sort.cpp)
# test_edge_sort checks the engine's in-place edge sort, an engine-internal header.
target_include_directories(test_edge_sort PRIVATE ${CMAKE_SOURCE_DIR})
peel_add_test(test_reference test_reference.cpp test_support.cpp reference_peel.cpp)
target_link_libraries(test_reference PRIVATE CGAL::CGAL)
peel_add_test(test_noise test_noise.cpp test_support.cpp)
# test_noise checks the greedy order itself, so it reads the engine's internal header.
target_include_directories(test_noise PRIVATE ${CMAKE_SOURCE_DIR})
peel_add_test(test_point_index test_point_index.cpp)
# test_point_index checks the μ stage's disc index, an engine-internal header.
target_include_directories(test_point_index PRIVATE ${CMAKE_SOURCE_DIR})
peel_add_test(test_chains test_chains.cpp test_support.cpp)
# test_chains holds the public filter limits (peel/reconstruct.hpp) to the engine's, an engine-internal header.
target_include_directories(test_chains PRIVATE ${CMAKE_SOURCE_DIR})
peel_add_test(test_cli test_cli.cpp test_support.cpp binary_fixtures.cpp)
add_dependencies(test_cli peel)
peel_add_test(test_outputs test_outputs.cpp test_support.cpp binary_fixtures.cpp)
add_dependencies(test_outputs peel)
peel_add_test(test_evaluate test_evaluate.cpp)
target_link_libraries(test_evaluate PRIVATE peel::evaluate)

# The quality bench's smoke check: peel evaluate on a tiny generated scene (bench/quality.py --smoke).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME quality_smoke
           COMMAND Python3::Interpreter ${CMAKE_SOURCE_DIR}/bench/quality.py --smoke --peel $<TARGET_FILE:peel>)
  set_tests_properties(quality_smoke PROPERTIES TIMEOUT 120)
endif()
# Outputs read by a client users open them in (tools/setup.sh installs it; skipped where absent).
if(EXISTS /usr/bin/python3)
  add_test(NAME client_open3d_reads_ply
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/clients/ply_open3d.py $<TARGET_FILE:peel>
                   ${CMAKE_CURRENT_BINARY_DIR}/tmp/open3d)
  set_tests_properties(client_open3d_reads_ply PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  add_test(NAME client_gdal_reads_gis_outputs
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/clients/gis_ogr.py $<TARGET_FILE:peel>
                   ${CMAKE_CURRENT_BINARY_DIR}/tmp/gis)
  set_tests_properties(client_gdal_reads_gis_outputs PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
peel_add_test(test_determinism test_determinism.cpp test_support.cpp)
add_dependencies(test_determinism peel)
peel_add_test(test_faults test_faults.cpp test_support.cpp)
peel_add_test(test_golden test_golden.cpp test_support.cpp)
add_dependencies(test_golden peel)
target_compile_definitions(test_golden PRIVATE PEEL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_faults peel)
peel_add_test(test_stream test_stream.cpp test_support.cpp)
# test_stream checks the hull filter of the streaming path's second pass, an engine-internal header.
target_include_directories(test_stream PRIVATE ${CMAKE_SOURCE_DIR})

# The Python module against the CLI (pytest; tools/setup.sh installs python3-pytest).
if(PEEL_PYTHON_FOUND)
  add_test(NAME python_module_equals_the_cli
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
  set_tests_properties(python_module_equals_the_cli PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PEEL_BINARY=$<TARGET_FILE:peel>;PYTHONDONTWRITEBYTECODE=1")
endif()

# The pictures: .png decoded by libpng's own reader, --size and --svg-points, paths that agree;
# and the .png read back by GDAL's PNG driver (skipped where GDAL's Python bindings are absent).
if(PEEL_PNG_LINKED)
  peel_add_test(test_png test_png.cpp test_support.cpp)
  target_include_directories(test_png PRIVATE ${CMAKE_SOURCE_DIR})  # the raster's header, io-internal
  target_link_libraries(test_png PRIVATE PNG::PNG)
  add_dependencies(test_png peel)
  if(EXISTS /usr/bin/python3)
    add_test(NAME client_gdal_reads_png
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/clients/png_gdal.py $<TARGET_FILE:peel>
                     ${CMAKE_CURRENT_BINARY_DIR}/tmp/png_gdal)
    set_tests_properties(client_gdal_reads_png PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endif()
endif()

# The record ranges peel-mpi's ranks read (io only; built with or without MPI).
peel_add_test(test_mpi_shares test_mpi_shares.cpp test_support.cpp binary_fixtures.cpp)

# peel-mpi against peel --stream on 1-4 ranks, and its failures (tests/mpi; CI runs as root).
if(PEEL_MPI_FOUND)
  set(peel_mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
  foreach(scene outliers lattice duplicates collinear files formats text ply_ascii tiny)
    add_test(NAME mpi_equals_stream_${scene}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/compare.sh $<TARGET_FILE:peel> $<TARGET_FILE:peel-mpi>
                     ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/tmp/mpi ${scene})
    set_tests_properties(mpi_equals_stream_${scene} PROPERTIES ENVIRONMENT "${peel_mpi_env}" TIMEOUT 300)
  endforeach()
  add_test(NAME mpi_faults
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/faults.sh $<TARGET_FILE:peel> $<TARGET_FILE:peel-mpi>
                   ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/tmp/mpi)
  set_tests_properties(mpi_faults PROPERTIES ENVIRONMENT "${peel_mpi_env}" TIMEOUT 300)
endif()
