# Fails when a binary holds a fused multiply-add instruction (CMakeLists.txt: the same bits on
# every instruction set need none, and GCC's vectoriser has emitted them despite
# -ffp-contract=off). cmake -DOBJDUMP=... -DBINARY=... -P no_fma_check.cmake
execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn ${BINARY}
                OUTPUT_VARIABLE listing RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "objdump failed on ${BINARY}")
endif()
string(REGEX MATCHALL "\tvfn?m(add|sub)[a-z0-9]*" fused "${listing}")
list(LENGTH fused count)
if(count GREATER 0)
  list(REMOVE_DUPLICATES fused)
  message(FATAL_ERROR "${BINARY}: ${count} FMA instructions (${fused})")
endif()
message(STATUS "${BINARY}: no FMA instructions")
