# magcone_embed_json(OUT_VAR WHAT DIR ORDER_NAME HEADER NAMESPACE TYPE FUNCTION): the rule
# that turns DIR's JSON files, in the order of the list variable ORDER_NAME, into a generated
# C++ source (embed_json.cmake), rebuilt when a file or the script changes; OUT_VAR gets its
# path, for the target's sources.
set(MAGCONE_EMBED_JSON_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/embed_json.cmake)
function(magcone_embed_json out_var what dir order_name header namespace type function)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/${what}s.cpp)
  file(GLOB files CONFIGURE_DEPENDS ${dir}/*.json)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} "-DORDER=${${order_name}}" -DDIR=${dir} -DWHAT=${what}
            -DORDER_NAME=${order_name} -DHEADER=${header} -DNAMESPACE=${namespace} -DTYPE=${type}
            -DFUNCTION=${function} -P ${MAGCONE_EMBED_JSON_SCRIPT}
    DEPENDS ${files} ${MAGCONE_EMBED_JSON_SCRIPT}
    COMMENT "Embedding the ${what}s (${dir})"
    VERBATIM)
  set(${out_var} ${out} PARENT_SCOPE)
endfunction()
