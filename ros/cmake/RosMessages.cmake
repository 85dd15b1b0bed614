# Message generation without catkin: Debian installs genmsg's generators as plain scripts
# (gencpp's gen_cpp.py, genpy's genmsg_py.py) and the message definitions they depend on
# under /usr/share/<package>/msg, so the headers and Python classes of our messages are two
# custom commands per message. The C++ headers go to <binary dir>/include/<namespace> (see
# RenameMessageNamespace.cmake for why the namespace is not the package's name), the Python
# package (for rospy clients such as the tests) to <binary dir>/python/<package>/msg.

find_program(SKELGRAPH_GENCPP gen_cpp.py PATHS /usr/lib/gencpp NO_DEFAULT_PATH)
find_program(SKELGRAPH_GENPY genmsg_py.py PATHS /usr/lib/genpy NO_DEFAULT_PATH)
find_path(SKELGRAPH_GENCPP_TEMPLATES msg.h.template PATHS /usr/share/gencpp NO_DEFAULT_PATH)
find_path(SKELGRAPH_STD_MSGS_DIR Header.msg PATHS /usr/share/std_msgs/msg NO_DEFAULT_PATH)
find_path(SKELGRAPH_GEOMETRY_MSGS_DIR Point.msg PATHS /usr/share/geometry_msgs/msg
  NO_DEFAULT_PATH)

# Sets SKELGRAPH_ROS_MESSAGES_FOUND and, when missing, SKELGRAPH_ROS_MESSAGES_MISSING.
set(SKELGRAPH_ROS_MESSAGES_MISSING "")
foreach(var SKELGRAPH_GENCPP SKELGRAPH_GENPY SKELGRAPH_GENCPP_TEMPLATES SKELGRAPH_STD_MSGS_DIR
    SKELGRAPH_GEOMETRY_MSGS_DIR)
  if(NOT ${var})
    list(APPEND SKELGRAPH_ROS_MESSAGES_MISSING ${var})
  endif()
endforeach()
if(SKELGRAPH_ROS_MESSAGES_MISSING STREQUAL "")
  set(SKELGRAPH_ROS_MESSAGES_FOUND TRUE)
else()
  set(SKELGRAPH_ROS_MESSAGES_FOUND FALSE)
endif()

# skelgraph_generate_messages(TARGET <name> PACKAGE <pkg> CPP_NAMESPACE <ns> MESSAGES <msg>...)
# adds an interface library <name> whose include directory holds the generated headers, and
# a target <name>_python that generates the Python package (built by ALL).
function(skelgraph_generate_messages)
  cmake_parse_arguments(ARG "" "TARGET;PACKAGE;CPP_NAMESPACE" "MESSAGES" ${ARGN})
  set(gencpp_dir ${CMAKE_CURRENT_BINARY_DIR}/gencpp)
  set(cpp_dir ${CMAKE_CURRENT_BINARY_DIR}/include/${ARG_CPP_NAMESPACE})
  set(py_root ${CMAKE_CURRENT_BINARY_DIR}/python)
  set(py_dir ${py_root}/${ARG_PACKAGE}/msg)
  file(MAKE_DIRECTORY ${gencpp_dir} ${cpp_dir} ${py_dir})
  set(msg_sources)
  foreach(msg ${ARG_MESSAGES})
    list(APPEND msg_sources ${CMAKE_CURRENT_SOURCE_DIR}/${msg})
  endforeach()
  # Every message may name the others: one include flag for our own folder.
  list(GET msg_sources 0 first_msg)
  get_filename_component(own_dir ${first_msg} DIRECTORY)
  set(include_flags -I${ARG_PACKAGE}:${own_dir} -Istd_msgs:${SKELGRAPH_STD_MSGS_DIR}
    -Igeometry_msgs:${SKELGRAPH_GEOMETRY_MSGS_DIR})

  set(headers)
  set(py_files)
  foreach(msg ${msg_sources})
    get_filename_component(name ${msg} NAME_WE)
    add_custom_command(OUTPUT ${cpp_dir}/${name}.h
      COMMAND ${Python_EXECUTABLE} ${SKELGRAPH_GENCPP} ${msg} ${include_flags}
        -p ${ARG_PACKAGE} -o ${gencpp_dir} -e ${SKELGRAPH_GENCPP_TEMPLATES}
      COMMAND ${CMAKE_COMMAND} -DIN=${gencpp_dir}/${name}.h -DOUT=${cpp_dir}/${name}.h
        -DPACKAGE=${ARG_PACKAGE} -DNAMESPACE=${ARG_CPP_NAMESPACE}
        -P ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/RenameMessageNamespace.cmake
      DEPENDS ${msg_sources} ${SKELGRAPH_GENCPP_TEMPLATES}/msg.h.template
        ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/RenameMessageNamespace.cmake
      COMMENT "Generating C++ header of ${ARG_PACKAGE}/${name}" VERBATIM)
    add_custom_command(OUTPUT ${py_dir}/_${name}.py
      COMMAND ${Python_EXECUTABLE} ${SKELGRAPH_GENPY} ${msg} ${include_flags}
        -p ${ARG_PACKAGE} -o ${py_dir}
      DEPENDS ${msg_sources}
      COMMENT "Generating Python class of ${ARG_PACKAGE}/${name}" VERBATIM)
    list(APPEND headers ${cpp_dir}/${name}.h)
    list(APPEND py_files ${py_dir}/_${name}.py)
  endforeach()
  # genpy's --initpy lists the modules it finds in the folder; the package itself needs an
  # __init__.py of its own to be importable.
  add_custom_command(OUTPUT ${py_dir}/__init__.py ${py_root}/${ARG_PACKAGE}/__init__.py
    COMMAND ${Python_EXECUTABLE} ${SKELGRAPH_GENPY} --initpy -p ${ARG_PACKAGE} -o ${py_dir}
    COMMAND ${CMAKE_COMMAND} -E touch ${py_root}/${ARG_PACKAGE}/__init__.py
    DEPENDS ${py_files}
    COMMENT "Generating the Python package ${ARG_PACKAGE}.msg" VERBATIM)

  add_custom_target(${ARG_TARGET}_headers DEPENDS ${headers})
  add_library(${ARG_TARGET} INTERFACE)
  target_include_directories(${ARG_TARGET} SYSTEM INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)
  add_dependencies(${ARG_TARGET} ${ARG_TARGET}_headers)
  add_custom_target(${ARG_TARGET}_python ALL
    DEPENDS ${py_dir}/__init__.py ${py_root}/${ARG_PACKAGE}/__init__.py)
  set(${ARG_TARGET}_PYTHON_DIR ${py_root} PARENT_SCOPE)
endfunction()
