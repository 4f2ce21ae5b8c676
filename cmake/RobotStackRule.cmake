# The one rule of the architecture, enforced by the build (DESIGN.md): a robot-stack library
# never includes a simulator header and never links the simulator (nor Box2D, which only sim
# links).
#  - Includes: each robot-stack library is compiled with MARBLEBOT_ROBOT_STACK defined, and
#    every header under include/marblebot/sim/ stops the compilation with #error when it is.
#  - Links: at configure time, every library a robot-stack library links (directly or through
#    other marblebot libraries) is checked; marblebot_sim or Box2D there is a configure error.

function(_marblebot_linked_targets target out_var)
  set(seen "")
  set(queue ${target})
  while(queue)
    list(POP_FRONT queue current)
    if(NOT TARGET ${current})
      continue()
    endif()
    get_target_property(aliased ${current} ALIASED_TARGET)
    if(aliased)
      set(current ${aliased})
    endif()
    if(current IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${current})
    get_target_property(type ${current} TYPE)
    set(links "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${current} LINK_LIBRARIES)
      if(direct)
        list(APPEND links ${direct})
      endif()
    endif()
    get_target_property(interface ${current} INTERFACE_LINK_LIBRARIES)
    if(interface)
      list(APPEND links ${interface})
    endif()
    foreach(link IN LISTS links)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
      list(APPEND queue ${link})
    endforeach()
  endwhile()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()

function(marblebot_enforce_robot_stack_rule)
  foreach(module IN LISTS ARGN)
    set(target marblebot_${module})
    target_compile_definitions(${target} PRIVATE MARBLEBOT_ROBOT_STACK)
    _marblebot_linked_targets(${target} linked)
    foreach(forbidden marblebot_sim box2d::box2d)
      if(forbidden IN_LIST linked)
        message(FATAL_ERROR "robot-stack library ${target} links ${forbidden} (directly or "
                            "through another library): the robot stack never sees the "
                            "simulator (DESIGN.md, the one rule)")
      endif()
    endforeach()
  endforeach()
endfunction()
