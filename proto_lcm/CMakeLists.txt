# The wire contract: .lcm files -> C++ headers (troupe::proto), a Java jar for
# lcm-spy, and Python modules. Regenerated whenever a .lcm file changes.
file(GLOB TROUPE_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)

set(cpp_headers)
set(py_modules)
set(java_sources)
foreach(f ${TROUPE_LCM_FILES})
  get_filename_component(n ${f} NAME_WE)
  list(APPEND cpp_headers ${gen}/cpp/troupe_lcm/${n}.hpp)
  list(APPEND py_modules ${gen}/python/troupe_lcm/${n}.py)
  list(APPEND java_sources ${gen}/java/troupe_lcm/${n}.java)
endforeach()

# The C++ decoders are hardened against garbled counts and lengths before use (harden_decoders.py).
add_custom_command(
  OUTPUT ${cpp_headers}
  COMMAND ${LCM_GEN} --cpp --cpp-std c++11 --cpp-hpath ${gen}/cpp ${TROUPE_LCM_FILES}
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/harden_decoders.py ${gen}/cpp/troupe_lcm
  DEPENDS ${TROUPE_LCM_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/harden_decoders.py
  COMMENT "lcm-gen: C++ headers")
add_custom_command(
  OUTPUT ${py_modules}
  COMMAND ${LCM_GEN} --python --ppath ${gen}/python ${TROUPE_LCM_FILES}
  DEPENDS ${TROUPE_LCM_FILES}
  COMMENT "lcm-gen: Python modules")
add_custom_target(troupe_lcm_gen ALL DEPENDS ${cpp_headers} ${py_modules})

add_library(troupe_proto INTERFACE)
add_library(troupe::proto ALIAS troupe_proto)
add_dependencies(troupe_proto troupe_lcm_gen)
target_include_directories(troupe_proto SYSTEM INTERFACE ${gen}/cpp)
target_include_directories(troupe_proto INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
# The trial secret's MACs (message_auth.hpp): OpenSSL's HMAC-SHA256 (the CPU's SHA instructions: a
# signed DATA costs about a fifth of libsodium's portable SHA-256), libsodium's random bytes and comparison.
add_library(troupe_auth STATIC message_auth.cpp)
target_include_directories(troupe_auth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_auth PUBLIC PkgConfig::SODIUM PRIVATE PkgConfig::LIBCRYPTO troupe::common)
# Lanes read without LCM's receive thread (lane_receiver.hpp).
add_library(troupe_lane_receiver STATIC lane_receiver.cpp)
target_include_directories(troupe_lane_receiver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(troupe_lane_receiver PUBLIC PkgConfig::LCM troupe::common)
target_link_libraries(troupe_proto INTERFACE PkgConfig::LCM troupe_auth troupe_lane_receiver)

if(TROUPE_BUILD_JAVA)
  find_package(Java 11 COMPONENTS Development)
  find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
  if(Java_FOUND AND LCM_JAR)
    set(TROUPE_JAR ${CMAKE_BINARY_DIR}/share/troupe_lcm.jar)
    add_custom_command(
      OUTPUT ${TROUPE_JAR}
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${gen}/java ${gen}/classes
      COMMAND ${LCM_GEN} --java --jpath ${gen}/java ${TROUPE_LCM_FILES}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/harden_java_decoders.py ${gen}/java/troupe_lcm ${TROUPE_LCM_FILES}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}/classes ${CMAKE_BINARY_DIR}/share
      COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -d ${gen}/classes -cp ${LCM_JAR} ${java_sources}
      COMMAND ${Java_JAR_EXECUTABLE} cf ${TROUPE_JAR} -C ${gen}/classes .
      DEPENDS ${TROUPE_LCM_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/harden_java_decoders.py
      COMMENT "lcm-gen + javac: troupe_lcm.jar for lcm-spy (its decoders hardened: harden_java_decoders.py)")
    add_custom_target(troupe_lcm_jar ALL DEPENDS ${TROUPE_JAR})
  else()
    message(WARNING "No javac or lcm.jar: the Java types for lcm-spy are not built")
  endif()
endif()
