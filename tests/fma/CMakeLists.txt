rayrobust_add_test(fma_twins_test SOURCES fma_twins_test.cpp LIBS rayrobust_verify)
if(RAYROBUST_FMA_VARIANTS)
  # The FMA build's object file shares no function with the rest of the program.
  add_test(NAME fma_symbols COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fma_symbols_test.sh ${CMAKE_NM}
                                    $<TARGET_OBJECTS:rayrobust_fma_kernels>)
endif()
