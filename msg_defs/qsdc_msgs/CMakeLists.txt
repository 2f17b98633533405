cmake_minimum_required(VERSION 3.22)
project(qsdc_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/DensityMatrix.msg"
  "msg/ChannelPacket.msg"
  "msg/Measurement.msg"
  "msg/Command.msg"
  "msg/ClassicalPacket.msg"
  "msg/PlantState.msg"
  "msg/QubitBatch.msg"
  "msg/KeyExchangeMessage.msg"
  DEPENDENCIES builtin_interfaces
)

# The PyPI wheels export *__rosidl_generator_py targets whose include path names
# the wheel build image's Python (/opt/python/...). Point them at this Python.
get_property(_imported_targets DIRECTORY PROPERTY IMPORTED_TARGETS)
foreach(_target IN LISTS _imported_targets)
  if(_target MATCHES "__rosidl_generator_py$")
    get_target_property(_dirs ${_target} INTERFACE_INCLUDE_DIRECTORIES)
    if(_dirs)
      list(FILTER _dirs EXCLUDE REGEX "^/opt/python/")
      list(APPEND _dirs ${Python3_INCLUDE_DIRS} ${Python3_NumPy_INCLUDE_DIRS})
      set_target_properties(${_target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_dirs}")
    endif()
  endif()
endforeach()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
