add_library(smx_bar SHARED src/foo.cpp)
smx_plugin(smx_foo_plugin SOURCES plugin/foo_plugin.cpp)
