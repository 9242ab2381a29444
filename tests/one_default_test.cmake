# One default per fact (issue 24): a number that is a fact of the robot is written once, in
# the constant that names it, and everything else takes that constant. Each row below is a
# fact: what it is, the regular expression of its literal and the one file allowed to write
# it (three list items a fact; the expressions hold no ';'). This
# fails when the literal appears in any other file of lib/, app/ or rt/, or more than once in
# its own. The firmware (firmware/) states its own values, checked against these at HELLO.
set(facts
    "encoder counts per revolution" "(^|[^0-9.'])28'?000([^0-9']|$)"
    "lib/kinematics/include/ddmr/kinematics/robot_description.hpp")

file(GLOB_RECURSE sources RELATIVE ${SRC} ${SRC}/lib/*.hpp ${SRC}/lib/*.cpp ${SRC}/lib/*.h
     ${SRC}/lib/*.c ${SRC}/app/*.hpp ${SRC}/app/*.cpp ${SRC}/rt/*.hpp ${SRC}/rt/*.cpp)
list(LENGTH sources n)
if(n LESS 50)
  message(FATAL_ERROR "only ${n} source files found under ${SRC}/lib, app, rt")
endif()

list(LENGTH facts n_items)
math(EXPR last "${n_items} - 1")
foreach(i RANGE 0 ${last} 3)
  math(EXPR i_pattern "${i} + 1")
  math(EXPR i_home "${i} + 2")
  list(GET facts ${i} what)
  list(GET facts ${i_pattern} pattern)
  list(GET facts ${i_home} home)
  set(failed FALSE)
  set(count 0)
  set(places "")
  foreach(f ${sources})
    file(STRINGS ${SRC}/${f} lines REGEX "${pattern}")
    foreach(line ${lines})
      math(EXPR count "${count} + 1")
      string(STRIP "${line}" line)
      list(APPEND places "  ${f}: ${line}")
      if(NOT f STREQUAL home)
        set(failed TRUE)
      endif()
    endforeach()
  endforeach()
  if(count GREATER 1)
    set(failed TRUE)
  endif()
  if(count EQUAL 0)
    message(SEND_ERROR "${what}: its default is not in ${home} any more (update this test)")
  elseif(failed)
    string(REPLACE ";" "\n" places "${places}")
    message(SEND_ERROR "${what}: written ${count} times; once is in ${home}, everything else "
                       "takes that constant:\n${places}")
  else()
    message(STATUS "${what}: once, in ${home}")
  endif()
endforeach()
