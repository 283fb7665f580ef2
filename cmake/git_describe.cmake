# Writes OUT (a header defining MSK_GIT_DESCRIBE) only when `git describe`
# changed, so a new commit recompiles one file, not the project.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE describe
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT describe)
  set(describe "unknown")
endif()
file(WRITE ${OUT}.tmp "#pragma once\n#define MSK_GIT_DESCRIBE \"${describe}\"\n")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different ${OUT}.tmp ${OUT})
file(REMOVE ${OUT}.tmp)
