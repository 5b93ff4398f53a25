# Benchmark drivers: the CGAL peers of bench/quality.py (one translation unit per peer).
add_executable(peel_peers peers.cpp peer_otr.cpp peer_alpha.cpp)
target_link_libraries(peel_peers PRIVATE peel::io peel::evaluate CGAL::CGAL peel_warnings)
