# The symbols of tests/firmware/one_table_footprint.cpp's object: the î table
# (current_table) is there, the coil table and the flux-limited tables are
# not. -DNM=... -DOBJECT=...
execute_process(COMMAND ${NM} -C ${OBJECT} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${NM} failed on ${OBJECT}")
endif()
if(NOT symbols MATCHES "power_optimal::current_table<double>")
  message(FATAL_ERROR "the object calling currents_optimal() holds no current_table:\n${symbols}")
endif()
if(symbols MATCHES "coil_table")
  message(FATAL_ERROR "the object calling only currents_optimal() holds a coil table:\n${symbols}")
endif()
if(symbols MATCHES "flux_limited")
  message(FATAL_ERROR "the object calling only currents_optimal() holds flux-limited data:\n${symbols}")
endif()
