# Load and bad-link fixtures for the tests and benchmarks across hosts (issue 26, item 3):
# smx_cpu_hog takes the cores, smx_badlink joins two network namespaces with delay and loss.
add_executable(smx_cpu_hog cpu_hog.cpp)
smx_warnings(smx_cpu_hog)
find_package(Threads REQUIRED)
target_link_libraries(smx_cpu_hog PRIVATE Threads::Threads)
add_executable(smx_badlink badlink.cpp)
smx_warnings(smx_badlink)
target_link_libraries(smx_badlink PRIVATE Threads::Threads)
