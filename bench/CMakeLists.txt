# Benchmark drivers live here; see bench/README.md.

# Read throughput of the point readers (bench/make_read_inputs.py writes the inputs).
add_executable(read_throughput read_throughput.cpp ${PROJECT_SOURCE_DIR}/tools/peel/huge_pages.cpp)  # allocates as peel does
target_link_libraries(read_throughput PRIVATE peel::io TBB::tbb peel_warnings)
# The same without peel's huge-page operator new: what a library user gets.
add_executable(read_throughput_lib read_throughput.cpp)
target_link_libraries(read_throughput_lib PRIVATE peel::io TBB::tbb peel_warnings)

# The CGAL peers of bench/quality.py (one translation unit per peer).
add_executable(peel_peers peers.cpp peer_otr.cpp peer_alpha.cpp)
target_link_libraries(peel_peers PRIVATE peel::io peel::evaluate CGAL::CGAL peel_warnings)
