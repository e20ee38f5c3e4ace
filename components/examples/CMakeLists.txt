smx_plugin(smx_examples_component SOURCES component/ticker.cpp component/relay.cpp component/sink.cpp
  component/slow_cloud_sink.cpp)
