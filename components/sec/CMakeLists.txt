# smx_sec: Semantic Event Chains on plain data (no DDS): scene graphs, extraction and de-noising
# (section 3.3, appendix A), similarity (appendix B), learning (section 3.4, appendix C),
# classification (section 4.3), the decomposition of chained recordings (section 4.3). Every src/*.cpp
# belongs to the library; the demonstration generator is smx_datasets_sec (datasets/).
file(GLOB SMX_SEC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smx_sec SHARED ${SMX_SEC_SOURCES})
target_include_directories(smx_sec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_sec PRIVATE fmt::fmt)
smx_warnings(smx_sec)

# The components: DemonstrationPlayer, SecExtractor, SecLearner, SecClassifier.
smx_plugin(smx_sec_component SOURCES component/player.cpp component/extractor.cpp component/learner.cpp LIBS smx_sec smx_datasets_sec fmt::fmt)
