smx_plugin(smx_examples SOURCES ticker.cpp relay.cpp sink.cpp)
