# ctest driver: install the current build into a private prefix, then configure, build and run
# test/consumer (a small controller: robot, settings, MPC update, planned forces; main.cpp)
# against it with nothing but CMAKE_PREFIX_PATH pointing at that prefix. The package carries
# the library's compile options (with LEGGED_NMPC_NATIVE the consumer gets -march=native too).
set(prefix "${BINARY_DIR}/consumer_test/prefix")
set(build "${BINARY_DIR}/consumer_test/build")
file(REMOVE_RECURSE "${prefix}" "${build}")

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install "${BINARY_DIR}" --prefix "${prefix}")
# The installed package is the library only: no test oracles (legged_nmpc_testing, its headers
# under legged_nmpc/testing/), and nothing of SuiteSparse (a test dependency) in its headers or
# its exported link interface.
if(EXISTS "${prefix}/include/legged_nmpc/testing")
  message(FATAL_ERROR "the install holds test headers: ${prefix}/include/legged_nmpc/testing")
endif()
file(GLOB_RECURSE installed_headers "${prefix}/include/legged_nmpc/*.h")
list(LENGTH installed_headers header_count)
if(header_count LESS 20)
  message(FATAL_ERROR "only ${header_count} headers installed under ${prefix}/include")
endif()
# Fails if a line of one of @p files matches @p regex; @p what says what such a line is.
function(forbid_lines files regex what)
  foreach(f ${files})
    file(STRINGS "${f}" hits REGEX "${regex}")
    if(hits)
      message(FATAL_ERROR "${f} ${what}: ${hits}")
    endif()
  endforeach()
endfunction()
forbid_lines("${installed_headers}" "#include.*(umfpack|cholmod|suitesparse|gtest|benchmark/)"
  "(installed header) includes a test dependency")
file(GLOB exported "${prefix}/lib*/cmake/legged_nmpc/*.cmake")
forbid_lines("${exported}" "(umfpack|cholmod|suitesparse|gtest)"
  "(exported package) references a test dependency")

run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/test/consumer" -B "${build}"
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
    -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
run(${CMAKE_COMMAND} --build "${build}")
# The consumer's compile line: SuiteSparse not on its include path; the library's CPU flags
# (-march=native exactly when the package says legged_nmpc_NATIVE) carried over.
file(READ "${build}/compile_commands.json" commands)
if(commands MATCHES "suitesparse")
  message(FATAL_ERROR "the consumer was compiled with SuiteSparse on its include path")
endif()
file(STRINGS "${build}/CMakeCache.txt" native_line REGEX "^LEGGED_NMPC_CONSUMER_NATIVE:")
if(native_line MATCHES "=(ON|TRUE|1)$")
  if(NOT commands MATCHES "-march=native")
    message(FATAL_ERROR "legged_nmpc_NATIVE is on but the consumer lacks -march=native")
  endif()
elseif(commands MATCHES "-march=native")
  message(FATAL_ERROR "legged_nmpc_NATIVE is off but the consumer got -march=native")
endif()
run("${build}/consumer" "${prefix}/share/legged_nmpc")
message(STATUS "consumer output:\n${last_output}")
string(FIND "${last_output}" "consumer OK" found)
if(found EQUAL -1)
  message(FATAL_ERROR "consumer did not report success")
endif()
