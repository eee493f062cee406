# ctest -R clang_format: fails listing every C++ file clang-format would change.
# Fix with: clang-format -i $(git ls-files '*.cc' '*.h')
file(GLOB_RECURSE _sources RELATIVE ${ROOT}
     ${ROOT}/manifest/*.cc ${ROOT}/manifest/*.h ${ROOT}/sim/*.cc ${ROOT}/sim/*.h
     ${ROOT}/policies/*.cc ${ROOT}/policies/*.h ${ROOT}/eval/*.cc ${ROOT}/eval/*.h
     ${ROOT}/tests/*.cc ${ROOT}/tests/*.h)
set(_bad "")
foreach(_file IN LISTS _sources)
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror --style=file ${ROOT}/${_file}
                  RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _rc EQUAL 0)
    list(APPEND _bad ${_file})
  endif()
endforeach()
if(_bad)
  string(REPLACE ";" "\n  " _list "${_bad}")
  message(FATAL_ERROR "clang-format would change:\n  ${_list}\nrun: clang-format -i <files>")
endif()
