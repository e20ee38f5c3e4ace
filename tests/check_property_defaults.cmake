# Issue 28: a property's default lives in its parameter struct (framework/include/smx/params.h binds a
# property to a member and reads the default from the struct), never as a literal in a plugin's
# describe() (the components' plugins and the benchmarks' in tools/bench; tests/plugins keep the plain
# m.property API under test). Counts the literal defaults (`.property("name", <number, bool or string literal>)`,
# `.enumeration("name", "<literal>", ...)`) per plugin source and fails when a file has more than
# tests/property_defaults_todo.txt still allows it (the files not moved to ParamBindings yet; an
# entry may only go down). Prints what is left.
#   cmake -DSOURCE_DIR=<repo> -P tests/check_property_defaults.cmake
file(GLOB_RECURSE sources RELATIVE ${SOURCE_DIR} ${SOURCE_DIR}/components/*.cpp ${SOURCE_DIR}/tools/bench/*.cpp)
file(STRINGS ${SOURCE_DIR}/tests/property_defaults_todo.txt todo REGEX "^[^#]")
set(allowed_files "")
foreach(line IN LISTS todo)
  string(REGEX MATCH "^([^ ]+) +([0-9]+)" m "${line}")
  set(allowed_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()
set(total 0)
set(bad "")
foreach(f IN LISTS sources)
  file(READ ${SOURCE_DIR}/${f} text)
  string(REGEX REPLACE "[\r\n\t ]+" " " text "${text}")
  string(REGEX MATCHALL "\\.(property|enumeration)\\( ?\"[a-z_0-9]+\", ?(-?[0-9.]|true|false|\")" hits "${text}")
  list(LENGTH hits n)
  if(n EQUAL 0)
    continue()
  endif()
  math(EXPR total "${total} + ${n}")
  if(NOT DEFINED allowed_${f})
    string(APPEND bad "\n  ${f}: ${n} literal default(s); bind them to the parameter struct (smx/params.h)")
  elseif(n GREATER allowed_${f})
    string(APPEND bad "\n  ${f}: ${n} literal default(s), tests/property_defaults_todo.txt allows ${allowed_${f}}")
  else()
    message(STATUS "still to move: ${f}: ${n}")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "property defaults written outside their parameter struct:${bad}")
endif()
message(STATUS "literal property defaults left: ${total}")
