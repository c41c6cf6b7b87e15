# sg_embed_text(OUT_CPP NAMESPACE ns NAMES n1 n2 … FILES f1 f2 …): generates OUT_CPP defining
# `std::string_view ns::n_i()` that returns the bytes of f_i, so the binary carries them (the demo
# report's JavaScript). String literals longer than 64 KiB trip -Woverlength-strings, so each file
# becomes an array of raw-string chunks joined once at first use.
function(sg_embed_text out_cpp)
  cmake_parse_arguments(E "" "NAMESPACE" "NAMES;FILES" ${ARGN})
  add_custom_command(
    OUTPUT ${out_cpp}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out_cpp} -DNS=${E_NAMESPACE} "-DNAMES=${E_NAMES}" "-DFILES=${E_FILES}"
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_text_run.cmake
    DEPENDS ${E_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_text_run.cmake
    COMMENT "Embedding ${E_NAMES}"
    VERBATIM)
endfunction()
