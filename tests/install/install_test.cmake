# ctest's install_consumer: `cmake --install` of this build into a fresh prefix, then a project
# outside the tree (tests/install/consumer) configured against it with find_package(ctvdb),
# built and run; and the installed ctvdb runs and finds its installed shaders.
# cmake -DBUILD=<ctvdb build folder> -DSOURCE=<ctvdb source> -DWORK=<scratch folder> -P install_test.cmake
foreach(var BUILD SOURCE WORK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_test.cmake needs -D${var}=...")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
set(prefix ${WORK}/prefix)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}${err}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(f bin/ctvdb include/ctvdb/sparse/ingest.h include/ctvdb/render/render_params.h
          share/ctvdb/shaders/raycast_main.frag.glsl)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()
file(GLOB_RECURSE config ${prefix}/*/ctvdbConfig.cmake)
if(NOT config)
  message(FATAL_ERROR "the install has no ctvdbConfig.cmake")
endif()

run("configuring the consumer" ${CMAKE_COMMAND} -S ${SOURCE}/tests/install/consumer -B ${WORK}/consumer -G Ninja
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run("building the consumer" ${CMAKE_COMMAND} --build ${WORK}/consumer)
run("running the consumer" ${WORK}/consumer/ctvdb_consumer)
message(STATUS "consumer: ${last_output}")
if(NOT last_output MATCHES "shaders ${prefix}/share/ctvdb/shaders")
  message(FATAL_ERROR "the consumer did not read the installed shaders: ${last_output}")
endif()

# The installed executable composes its shaders from the installed units (share/ctvdb/shaders).
run("the installed ctvdb" ${prefix}/bin/ctvdb phantom ${WORK}/p.mhd --dims 16 16 16)
run("the installed ctvdb's shader" ${CMAKE_COMMAND} -E env CTVDB_QUIET=1
    ${prefix}/bin/ctvdb render ${WORK}/p.mhd --no-cache --dump-shader)
if(NOT last_output MATCHES "#version 450 core")
  message(FATAL_ERROR "the installed ctvdb composed no shader: ${last_output}")
endif()
