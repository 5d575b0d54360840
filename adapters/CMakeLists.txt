add_subdirectory(common)

# Engine adapters, one plugin module each. An adapter whose library is
# missing (or whose sources are not written yet) is left out with a status
# line; everything else still builds and runs.
foreach(engine IN LISTS STEPBENCH_ALL_ADAPTERS)
  string(TOUPPER ${engine} ENGINE)
  if(NOT STEPBENCH_HAVE_${ENGINE})
    message(STATUS "stepbench: adapter ${engine} left out: its library was not found")
  elseif(NOT STEPBENCH_ADAPTER_${ENGINE})
    message(STATUS "stepbench: adapter ${engine} left out: STEPBENCH_ADAPTER_${ENGINE}=OFF")
  elseif(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${engine}/CMakeLists.txt)
    message(STATUS "stepbench: adapter ${engine} left out: library found, adapter not written yet")
  else()
    message(STATUS "stepbench: adapter ${engine} enabled")
    add_subdirectory(${engine})
  endif()
endforeach()
