# Fails when a binary holds a fused multiply-add instruction (CMakeLists.txt: the same bits on
# every instruction set need none, and GCC's vectoriser has emitted them despite
# -ffp-contract=off). cmake -DOBJDUMP=... -DBINARY=... -P no_fma_check.cmake
execute_process(COMMAND ${OBJDUMP} -d -C --no-show-raw-insn ${BINARY}
                OUTPUT_VARIABLE listing RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "objdump failed on ${BINARY}")
endif()
# The one exception: the reference flight compiled as a straightforward build would
# (quadtune::reference_native, bench/CMakeLists.txt), a yardstick for the benchmark. Its
# functions' listings are cut out, each from its header line ("<address> <name>:", where calls
# to it are indented) to the blank line that ends it.
string(REGEX MATCHALL "\n[0-9a-f]+ <[^\n]*quadtune::reference_native::[^\n]*>:\n" headers
       "${listing}")
foreach(header IN LISTS headers)
  string(FIND "${listing}" "${header}" at)
  string(SUBSTRING "${listing}" ${at} -1 rest)
  string(FIND "${rest}" "\n\n" length)
  if(length EQUAL -1)
    string(LENGTH "${rest}" length)
  endif()
  string(SUBSTRING "${listing}" 0 ${at} head)
  string(SUBSTRING "${rest}" ${length} -1 tail)
  set(listing "${head}${tail}")
endforeach()
string(REGEX MATCHALL "\tvfn?m(add|sub)[a-z0-9]*" fused "${listing}")
list(LENGTH fused count)
if(count GREATER 0)
  list(REMOVE_DUPLICATES fused)
  message(FATAL_ERROR "${BINARY}: ${count} FMA instructions (${fused})")
endif()
message(STATUS "${BINARY}: no FMA instructions")
